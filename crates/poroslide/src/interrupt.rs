//! Cancelling long computations from another thread: [`Interrupt`].

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

/// A cancellation token for long computations (the model fits of
/// [`crate::fit_campaign`]): a shared flag that any thread may set and that the
/// computation polls, ending early with an error of its own (for the fits,
/// [`crate::FitError::Interrupted`]).
///
/// Clones share one flag: keep a clone, hand the other to the computation, and call
/// [`Interrupt::trigger`] from a signal handler, a GUI or another thread. A token
/// that is never triggered changes no result: polling it only reads the flag.
/// [`Interrupt::default`] (= [`Interrupt::new`]) is such a token, for callers that
/// never cancel. A triggered token stays triggered; use a new one for the next
/// computation.
///
/// All tokens compare equal: a token is not part of what is computed, so two sets
/// of options that differ only in their tokens describe the same computation.
///
/// ```
/// use poroslide::Interrupt;
/// let token = Interrupt::new();
/// let for_the_worker = token.clone();
/// assert!(!for_the_worker.is_triggered());
/// token.trigger();
/// assert!(for_the_worker.is_triggered());
/// ```
#[derive(Clone, Default)]
pub struct Interrupt(Arc<AtomicBool>);

impl Interrupt {
    /// A token that is not triggered.
    pub fn new() -> Self {
        Self::default()
    }

    /// Ask every computation polling this token (or a clone of it) to stop.
    pub fn trigger(&self) {
        self.0.store(true, Ordering::Relaxed);
    }

    /// Whether [`Interrupt::trigger`] was called on this token or a clone of it.
    pub fn is_triggered(&self) -> bool {
        self.0.load(Ordering::Relaxed)
    }
}

impl std::fmt::Debug for Interrupt {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Interrupt")
            .field("triggered", &self.is_triggered())
            .finish()
    }
}

impl PartialEq for Interrupt {
    /// Always true (see the type's documentation).
    fn eq(&self, _other: &Self) -> bool {
        true
    }
}
