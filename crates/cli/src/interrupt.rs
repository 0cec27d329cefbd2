//! Ctrl-C (SIGINT) during a streamed output: the rows written so far are flushed and the
//! command stops with exit code 130, instead of dying with its buffer unwritten. A second
//! Ctrl-C ends the process at once.

use std::sync::atomic::{AtomicBool, Ordering};

static REQUESTED: AtomicBool = AtomicBool::new(false);

extern "C" fn on_interrupt(_: libc::c_int) {
    if REQUESTED.swap(true, Ordering::SeqCst) {
        // SAFETY: _exit is async-signal-safe.
        unsafe { libc::_exit(130) };
    }
}

/// While alive, SIGINT sets the flag [`requested`] reads instead of ending the process;
/// dropped, the previous disposition returns.
pub struct Guard {
    previous: libc::sighandler_t,
}

impl Guard {
    /// Installs the handler.
    pub fn install() -> Self {
        REQUESTED.store(false, Ordering::SeqCst);
        let handler = on_interrupt as extern "C" fn(libc::c_int) as libc::sighandler_t;
        // SAFETY: the handler only touches an atomic and calls _exit.
        let previous = unsafe { libc::signal(libc::SIGINT, handler) };
        Self { previous }
    }
}

impl Drop for Guard {
    fn drop(&mut self) {
        // SAFETY: restores the disposition signal() returned.
        unsafe { libc::signal(libc::SIGINT, self.previous) };
    }
}

/// Whether SIGINT came since [`Guard::install`].
pub fn requested() -> bool {
    REQUESTED.load(Ordering::SeqCst)
}
