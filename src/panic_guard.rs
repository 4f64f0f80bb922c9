//! A dependency that panics on malformed input (mesh-loader indexes a COLLADA file's arrays with
//! its unchecked indices; found by fuzzing) must give nac-sim's one-line error, not a crash: the
//! call runs under `catch_unwind`, and the panic's message, instead of being printed by the
//! panic hook, becomes the error.

use std::cell::Cell;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::Once;

thread_local! {
    /// Whether this thread is inside [`catch_quietly`].
    static QUIET: Cell<bool> = const { Cell::new(false) };
}

static HOOK: Once = Once::new();

/// Runs `f`; a panic inside it is returned as its message (and not printed). Only for calls
/// that own everything they touch: whatever `f` half-built is dropped with the panic.
pub fn catch_quietly<T>(f: impl FnOnce() -> T) -> Result<T, String> {
    HOOK.call_once(|| {
        let previous = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            if !QUIET.with(Cell::get) {
                previous(info);
            }
        }));
    });
    let was = QUIET.with(|q| q.replace(true));
    let result = catch_unwind(AssertUnwindSafe(f));
    QUIET.with(|q| q.set(was));
    result.map_err(|payload| {
        payload
            .downcast_ref::<&str>()
            .map(|s| (*s).to_string())
            .or_else(|| payload.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "a panic without a message".into())
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_panic_becomes_its_message_and_a_value_passes_through() {
        assert_eq!(catch_quietly(|| 3), Ok(3));
        let v: Vec<u32> = Vec::new();
        let err = catch_quietly(|| v[2]).unwrap_err();
        assert!(err.contains("index out of bounds"), "{err}");
    }
}
