//! Runs fuzz inputs through a target's body and says, one line per file, what happened:
//!
//!     cargo run --release --manifest-path fuzz/Cargo.toml --example replay -- TARGET FILE...
//!
//! `ok`, or the panic's message (the first line of it). For the engine target it also prints
//! the decoded case in its JSON form (non-finite numbers as `null`; the Debug form follows),
//! so that a binary crash file becomes a readable reproducer.

use std::panic;

fn main() {
    let mut args = std::env::args().skip(1);
    let Some(target) = args.next() else {
        eprintln!("usage: replay scenario|share_link|lqr|duct|engine|ensemble_spec|ensemble_merge FILE...");
        std::process::exit(2);
    };
    let body: fn(&[u8]) = match target.as_str() {
        "scenario" => aeroprop_fuzz::scenario,
        "share_link" => aeroprop_fuzz::share_link,
        "lqr" => aeroprop_fuzz::lqr,
        "duct" => aeroprop_fuzz::duct,
        "engine" => aeroprop_fuzz::engine,
        "ensemble_spec" => aeroprop_fuzz::ensemble_spec,
        "ensemble_merge" => aeroprop_fuzz::ensemble_merge,
        other => {
            eprintln!("no target '{other}'");
            std::process::exit(2);
        }
    };
    panic::set_hook(Box::new(|_| {}));
    let mut failed = 0;
    for file in args {
        let data = std::fs::read(&file).unwrap_or_else(|e| panic!("{file}: {e}"));
        if target == "engine" {
            if let Some(case) = aeroprop_fuzz::engine_input::decode(&data) {
                println!(
                    "{file}: case {}",
                    serde_json::to_string(&case).unwrap_or_default()
                );
                println!("{file}: case {case:?}");
            }
        }
        match panic::catch_unwind(|| body(&data)) {
            Ok(()) => println!("{file}: ok"),
            Err(p) => {
                failed += 1;
                let message = aeroprop_fuzz::panic_message(&*p);
                println!("{file}: PANIC {}", message.replace('\n', " | "));
            }
        }
    }
    std::process::exit(i32::from(failed > 0));
}
