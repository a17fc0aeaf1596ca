//! Long work off the Python thread: the work runs on a worker thread, the calling thread
//! waits with the GIL released and checks for signals every 50 ms. On Ctrl-C (or any signal
//! handler raising) it raises the work's cancel flag, waits for the worker to stop — the squat
//! stops at its next step — and re-raises the `KeyboardInterrupt`; a panic on the worker is a
//! `RuntimeError`, never a crash of the interpreter.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{RecvTimeoutError, channel};
use std::time::Duration;

use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;

/// How often the waiting thread looks for a pending signal.
const SIGNAL_CHECK_INTERVAL: Duration = Duration::from_millis(50);

/// Runs `work` on a worker thread with the GIL released; `cancel` is raised if a signal
/// handler raises (Ctrl-C), and that exception returned once the worker has stopped.
pub(crate) fn run<T: Send + 'static>(
    py: Python<'_>,
    cancel: Arc<AtomicBool>,
    work: impl FnOnce() -> T + Send + 'static,
) -> PyResult<T> {
    let (tx, mut rx) = channel();
    let worker = std::thread::Builder::new()
        .name("kneesim".into())
        .spawn(move || {
            let _ = tx.send(work());
        })
        .map_err(|e| PyRuntimeError::new_err(format!("cannot start the worker thread: {e}")))?;
    loop {
        let (back, received) = py.detach(move || {
            let r = rx.recv_timeout(SIGNAL_CHECK_INTERVAL);
            (rx, r)
        });
        rx = back;
        match received {
            Ok(value) => {
                let _ = worker.join();
                return Ok(value);
            }
            Err(RecvTimeoutError::Timeout) => {
                if let Err(interrupt) = py.check_signals() {
                    cancel.store(true, Ordering::Relaxed);
                    let _ = py.detach(move || worker.join());
                    return Err(interrupt);
                }
            }
            Err(RecvTimeoutError::Disconnected) => {
                let _ = worker.join();
                return Err(PyRuntimeError::new_err(
                    "kneesim: the simulation thread panicked (a bug in kneesim: please report it with the input)",
                ));
            }
        }
    }
}
