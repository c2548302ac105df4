//! Replays every committed corpus input through its target's body on stable Rust, without
//! libFuzzer: `cargo test --manifest-path fuzz/Cargo.toml`. An input that makes a target panic
//! fails here with the file's name; libFuzzer's crash files (fuzz/artifacts/TARGET/) replay the
//! same way after copying them into fuzz/corpus/TARGET/.

use std::path::Path;

fn replay(target: &str, body: fn(&[u8])) {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("corpus")
        .join(target);
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|entry| entry.expect("a directory entry").path())
        .filter(|p| p.is_file())
        .collect();
    files.sort();
    assert!(!files.is_empty(), "no corpus in {}", dir.display());
    let mut failed = Vec::new();
    for file in &files {
        let data = std::fs::read(file).expect("a corpus file");
        let name = file.file_name().unwrap().to_string_lossy().into_owned();
        if let Err(panic) = std::panic::catch_unwind(|| body(&data)) {
            let message = aeroprop_fuzz::panic_message(&*panic);
            failed.push(format!("{target}/{name}: {message}"));
        }
    }
    assert!(
        failed.is_empty(),
        "{} of {} inputs failed:\n{}",
        failed.len(),
        files.len(),
        failed.join("\n")
    );
}

/// One test per target, named after it, replaying its corpus.
macro_rules! corpus {
    ($($target:ident),*) => {$(
        #[test]
        fn $target() {
            replay(stringify!($target), aeroprop_fuzz::$target);
        }
    )*};
}

corpus!(
    scenario,
    share_link,
    lqr,
    duct,
    engine,
    ensemble_spec,
    ensemble_merge
);
