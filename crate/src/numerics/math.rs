//! The transcendental functions of the core, the same code on every target.
//!
//! `f64::exp`, `ln`, `powf`, `sin`... call the system's libm natively (glibc on Linux, another
//! on macOS or Windows) and Rust's port of musl's libm (the `libm` crate, inside
//! compiler-builtins) in wasm. Both are accurate to about an ulp but not the same ulp, and over
//! the thousands of steps of a run those differences grew to about 1e-6 of a column's scale
//! between `aeroprop run` and the page. Every transcendental call of the core goes through this
//! module instead, which is the `libm` crate on every target: the native build and the wasm
//! build compute bit-identical numbers, so the page's CSV equals the CLI's byte for byte
//! (tests/cli-page-parity.test.mjs, tests/csv-export.test.mjs).
//!
//! What can stay on std: `sqrt`, `abs`, `mul_add`, `floor`, `round`, `min`/`max`, `clamp` are
//! exact or correctly rounded by IEEE 754 on every target. `powi` with a constant exponent 2
//! (the only ones the core has) is folded to `x * x` by LLVM, and otherwise lowers to
//! compiler-builtins' `__powidf2` (square-and-multiply) on both targets. nalgebra's `norm()` is
//! a sum of squares and a `sqrt`.
//!
//! A test below reads the core's sources and fails on a std transcendental call outside the
//! test modules, so a new one is routed here too.

/// e^x.
#[inline]
pub fn exp(x: f64) -> f64 {
    libm::exp(x)
}

/// Natural logarithm.
#[inline]
pub fn ln(x: f64) -> f64 {
    libm::log(x)
}

/// Base-2 logarithm.
#[inline]
pub fn log2(x: f64) -> f64 {
    libm::log2(x)
}

/// x^y.
#[inline]
pub fn powf(x: f64, y: f64) -> f64 {
    libm::pow(x, y)
}

/// Base-10 logarithm.
#[inline]
pub fn log10(x: f64) -> f64 {
    libm::log10(x)
}

/// The angle of (x, y) from the positive x axis, in (-pi, pi].
#[inline]
pub fn atan2(y: f64, x: f64) -> f64 {
    libm::atan2(y, x)
}

/// Cube root.
#[inline]
pub fn cbrt(x: f64) -> f64 {
    libm::cbrt(x)
}

/// Sine (radians).
#[inline]
pub fn sin(x: f64) -> f64 {
    libm::sin(x)
}

/// Cosine (radians).
#[inline]
pub fn cos(x: f64) -> f64 {
    libm::cos(x)
}

/// (sin x, cos x), as `f64::sin_cos`.
#[inline]
pub fn sin_cos(x: f64) -> (f64, f64) {
    libm::sincos(x)
}

/// Tangent (radians).
#[inline]
pub fn tan(x: f64) -> f64 {
    libm::tan(x)
}

/// Arcsine (radians).
#[inline]
pub fn asin(x: f64) -> f64 {
    libm::asin(x)
}

/// Arctangent (radians).
#[inline]
pub fn atan(x: f64) -> f64 {
    libm::atan(x)
}

#[cfg(test)]
mod tests {
    use std::path::{Path, PathBuf};

    /// The std methods that call the platform's libm (`.name(`), and `f64::name` paths.
    const STD_TRANSCENDENTALS: &[&str] = &[
        "exp", "exp2", "exp_m1", "ln", "ln_1p", "log", "log10", "log2", "powf", "sin", "cos",
        "tan", "sin_cos", "asin", "acos", "atan", "atan2", "sinh", "cosh", "tanh", "asinh",
        "acosh", "atanh", "hypot", "cbrt",
    ];

    fn sources(dir: &Path, out: &mut Vec<PathBuf>) {
        for entry in std::fs::read_dir(dir).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                sources(&path, out);
            } else if path.extension().is_some_and(|e| e == "rs") {
                out.push(path);
            }
        }
    }

    #[test]
    fn the_core_calls_no_std_transcendental_outside_its_tests() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
        let mut files = Vec::new();
        sources(&root, &mut files);
        let mut found = Vec::new();
        for file in files {
            let name = file
                .strip_prefix(&root)
                .unwrap()
                .to_string_lossy()
                .replace('\\', "/");
            // The unit tests (a `#[cfg(test)]` module at the end of a file, or its own
            // `tests.rs`) may use std.
            if name == "numerics/math.rs" || name.ends_with("/tests.rs") {
                continue;
            }
            let text = std::fs::read_to_string(&file).unwrap();
            let code = text.split("#[cfg(test)]").next().unwrap();
            for (i, line) in code.lines().enumerate() {
                let line = line.split("//").next().unwrap();
                for f in STD_TRANSCENDENTALS {
                    if line.contains(&format!(".{f}(")) || line.contains(&format!("f64::{f}")) {
                        found.push(format!("{name}:{}: {f}: {}", i + 1, line.trim()));
                    }
                }
            }
        }
        assert!(
            found.is_empty(),
            "call crate::numerics::math instead:\n{}",
            found.join("\n")
        );
    }

    #[test]
    fn the_functions_are_std_s_to_an_ulp() {
        let close = |a: f64, b: f64| (a - b).abs() <= 2.0 * f64::EPSILON * a.abs().max(b.abs());
        for x in [-3.7, -1.0, -0.2, 0.3, 0.9, 1.0, 2.5, 17.0] {
            assert!(close(super::exp(x), x.exp()), "exp {x}");
            assert!(
                close(super::sin(x), x.sin()) && close(super::cos(x), x.cos()),
                "{x}"
            );
            assert_eq!(
                super::sin_cos(x),
                (super::sin(x), super::cos(x)),
                "sin_cos {x}"
            );
            assert!(
                close(super::tan(x), x.tan()) && close(super::atan(x), x.atan()),
                "{x}"
            );
            assert!(close(super::cbrt(x), x.cbrt()), "cbrt {x}");
            assert!(close(super::atan2(x, -0.7), x.atan2(-0.7)), "atan2 {x}");
            let y = x.abs();
            assert!(close(super::ln(y), y.ln()) && close(super::powf(y, 1.4), y.powf(1.4)));
            assert!(close(super::log10(y), y.log10()), "log10 {y}");
            let s = x / 20.0;
            assert!(close(super::asin(s), s.asin()), "asin {s}");
        }
    }
}
