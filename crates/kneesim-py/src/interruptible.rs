//! Long work off the Python thread: the work runs on a worker thread, the calling thread
//! waits with the GIL released, checks for signals every 50 ms and hands the work's progress
//! messages to a Python callback (with the GIL held). On Ctrl-C (or any signal handler or
//! callback raising) it raises the work's cancel flag, waits for the worker to stop — the
//! squat stops at its next step — and re-raises the exception; a panic on the worker is a
//! `RuntimeError`, never a crash of the interpreter.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{RecvTimeoutError, Sender, channel};
use std::time::Duration;

use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;

/// How often the waiting thread looks for a pending signal.
const SIGNAL_CHECK_INTERVAL: Duration = Duration::from_millis(50);

/// What the worker sends the waiting thread.
pub(crate) enum Message<T, P> {
    /// A progress report, for the caller's callback.
    Progress(P),
    /// The work's result.
    Done(T),
}

/// Runs `work` on a worker thread with the GIL released. `work` may send progress reports
/// through the sender it is given; each goes to `on_progress` on the calling thread. `cancel`
/// is raised if a signal handler or `on_progress` raises, and that exception returned once
/// the worker has stopped.
pub(crate) fn run<T: Send + 'static, P: Send + 'static>(
    py: Python<'_>,
    cancel: Arc<AtomicBool>,
    work: impl FnOnce(Sender<Message<T, P>>) -> T + Send + 'static,
    mut on_progress: impl FnMut(Python<'_>, P) -> PyResult<()>,
) -> PyResult<T> {
    let (tx, mut rx) = channel();
    let worker = std::thread::Builder::new()
        .name("kneesim".into())
        .spawn(move || {
            let value = work(tx.clone());
            let _ = tx.send(Message::Done(value));
        })
        .map_err(|e| PyRuntimeError::new_err(format!("cannot start the worker thread: {e}")))?;
    loop {
        let (back, received) = py.detach(move || {
            let r = rx.recv_timeout(SIGNAL_CHECK_INTERVAL);
            (rx, r)
        });
        rx = back;
        // Signals are looked at on every wake-up: progress reports can come faster than the
        // timeout, which then never fires.
        let failure = match received {
            Ok(Message::Done(value)) => {
                let _ = worker.join();
                return Ok(value);
            }
            Ok(Message::Progress(p)) => on_progress(py, p).and_then(|()| py.check_signals()).err(),
            Err(RecvTimeoutError::Timeout) => py.check_signals().err(),
            Err(RecvTimeoutError::Disconnected) => {
                let _ = worker.join();
                return Err(PyRuntimeError::new_err(
                    "kneesim: the simulation thread panicked (a bug in kneesim: please report it with the input)",
                ));
            }
        };
        if let Some(error) = failure {
            cancel.store(true, Ordering::Relaxed);
            let _ = py.detach(move || worker.join());
            return Err(error);
        }
    }
}
