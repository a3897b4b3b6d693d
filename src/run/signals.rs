//! SIGINT and SIGTERM: a flag the run loops poll between generations, so that a run
//! stops at a consistent point (the end of a generation), writes its checkpoint and an
//! "interrupted" summary, and exits 130 (SIGINT) or 143 (SIGTERM). A second signal of the
//! same kind while the first is being handled ends the process at once (the default
//! action), for a user who does not want to wait for the generation to end.
//!
//! A host that catches the signal itself (the Python module, where Python owns SIGINT and
//! turns it into KeyboardInterrupt) installs no handler: it sets the same flag with
//! [`request`], so the run stops exactly as on the signal, and [`clear`]s it afterwards.
//!
//! A closed stdout or stderr is not a signal matter: Rust ignores SIGPIPE, so writes to a
//! closed pipe return EPIPE, which [`crate::io::output::say`] drops.

use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{Arc, OnceLock};

struct Flags {
    signal: Arc<AtomicUsize>,
    seen: Arc<AtomicBool>,
}

static FLAGS: OnceLock<Flags> = OnceLock::new();
static INSTALLED: OnceLock<()> = OnceLock::new();

fn flags() -> &'static Flags {
    FLAGS.get_or_init(|| Flags {
        signal: Arc::new(AtomicUsize::new(0)),
        seen: Arc::new(AtomicBool::new(false)),
    })
}

/// Install the handlers (once per process; later calls do nothing). Until then (or a
/// [`request`]) [`interrupted`] is always None, so library users and tests that do not
/// install them keep the default behaviour.
pub fn install() -> std::io::Result<()> {
    if INSTALLED.get().is_some() {
        return Ok(());
    }
    let flags = flags();
    for sig in [signal_hook::consts::SIGINT, signal_hook::consts::SIGTERM] {
        // Registered first, so it runs before the flag is set: the second signal exits.
        signal_hook::flag::register_conditional_default(sig, Arc::clone(&flags.seen))?;
        signal_hook::flag::register(sig, Arc::clone(&flags.seen))?;
        signal_hook::flag::register_usize(sig, Arc::clone(&flags.signal), sig as usize)?;
    }
    let _ = INSTALLED.set(());
    Ok(())
}

/// Stop as if `signal` had come: every run loop of this process finishes its generation,
/// checkpoints and returns [`Interrupted`]. For a host that owns the signal itself.
pub fn request(signal: i32) {
    flags()
        .signal
        .store(signal.max(0) as usize, Ordering::SeqCst);
}

/// Forget a stop that has been handled, so that the next run in this process goes on
/// (the Python module after a KeyboardInterrupt). A no-op while none is pending.
pub fn clear() {
    if let Some(f) = FLAGS.get() {
        f.signal.store(0, Ordering::SeqCst);
        f.seen.store(false, Ordering::SeqCst);
    }
}

/// The signal received since [`install`], if any (SIGINT = 2, SIGTERM = 15).
pub fn interrupted() -> Option<i32> {
    let s = FLAGS.get()?.signal.load(Ordering::SeqCst);
    (s != 0).then_some(s as i32)
}

/// The shell's exit status for a process ended by `signal`: 128 + its number.
pub fn exit_code(signal: i32) -> u8 {
    (128 + signal).clamp(0, 255) as u8
}

/// A run stopped by a signal after its checkpoint and summary were written.
#[derive(Debug, Clone, PartialEq)]
pub struct Interrupted {
    pub signal: i32,
    /// The last generation finished (and checkpointed).
    pub generation: u32,
    pub dir: PathBuf,
}

impl Interrupted {
    /// The shell's exit status for a process ended by the signal: 128 + its number.
    pub fn exit_code(&self) -> u8 {
        exit_code(self.signal)
    }

    pub fn signal_name(&self) -> &'static str {
        match self.signal {
            signal_hook::consts::SIGINT => "SIGINT",
            signal_hook::consts::SIGTERM => "SIGTERM",
            _ => "a signal",
        }
    }
}

impl std::fmt::Display for Interrupted {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "interrupted by {} after generation {}; checkpoint written; continue with: crumble run --resume {}",
            self.signal_name(),
            self.generation,
            self.dir.display()
        )
    }
}

impl std::error::Error for Interrupted {}
