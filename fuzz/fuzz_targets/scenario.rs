//! Fuzz the scenario parser, the planner and the solver setup: any UTF-8 text must give a
//! scenario or a clear error, never a panic, a hang or an out-of-memory. See docs/fuzzing.md.
#![no_main]

use libfuzzer_sys::fuzz_target;

#[path = "../../crates/sph-core/tests/support/fuzz_path.rs"]
mod fuzz_path;

fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        let _ = fuzz_path::exercise(text);
    }
});
