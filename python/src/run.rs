//! Running a [`Job`] from Python: on a worker thread with the GIL released, the calling
//! thread waking every [`POLL`] to run Python's signal handlers (Ctrl-C cancels the job
//! and raises `KeyboardInterrupt`) and to deliver progress to the callback with the GIL
//! held. The job's [`Progress`] only records what happened; nothing Python runs on the
//! worker threads.

use std::sync::{Arc, Condvar, Mutex, PoisonError};
use std::time::Duration;

use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;

use mls_slicer::{CancelToken, Error, Job, Progress, Sliced, Stage};

use crate::job_error;

/// How often the calling thread checks for signals and delivers progress.
const POLL: Duration = Duration::from_millis(50);

/// How long a cancelled job is waited for before Python is given back its exception.
const STOP_WAIT: Duration = Duration::from_secs(1);

/// The most progress events kept between two polls (counts are merged, so only stage
/// starts add up; a runaway is cut rather than grown without bound).
const MAX_EVENTS: usize = 4096;

/// One progress event: `(stage, done, total)` as the callback receives it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct Event {
    stage: &'static str,
    done: usize,
    total: usize,
    /// A stage starting (never merged with the counts after it).
    start: bool,
}

#[derive(Debug, Default)]
struct State {
    /// The stage running, its layers done and their total.
    current: Option<(&'static str, usize, usize)>,
    events: Vec<Event>,
    notices: Vec<String>,
}

/// The job's [`Progress`]: what happened since the last poll.
#[derive(Debug, Default)]
struct Recorder(Mutex<State>);

impl Recorder {
    fn with<R>(&self, f: impl FnOnce(&mut State) -> R) -> R {
        f(&mut self.0.lock().unwrap_or_else(PoisonError::into_inner))
    }

    /// Records a count, merged into the last event when that is a count of the same stage.
    fn count(&self, stage: &'static str, done: usize, total: usize) {
        self.with(|s| {
            let event = Event {
                stage,
                done,
                total,
                start: false,
            };
            let full = s.events.len() >= MAX_EVENTS;
            match s.events.last_mut() {
                Some(last) if !last.start && last.stage == stage => *last = event,
                _ if !full => s.events.push(event),
                _ => {}
            }
        });
    }

    fn take(&self) -> (Vec<Event>, Vec<String>) {
        self.with(|s| {
            (
                std::mem::take(&mut s.events),
                std::mem::take(&mut s.notices),
            )
        })
    }
}

impl Progress for Recorder {
    fn stage(&self, stage: Stage) {
        let total = match stage {
            Stage::Contours { total } | Stage::Measure { total } => total,
            _ => 0,
        };
        let name = stage.name();
        self.with(|s| {
            s.current = Some((name, 0, total));
            if s.events.len() < MAX_EVENTS {
                s.events.push(Event {
                    stage: name,
                    done: 0,
                    total,
                    start: true,
                });
            }
        });
    }

    fn layer_done(&self) {
        let current = self.with(|s| {
            s.current.as_mut().map(|(stage, done, total)| {
                *done += 1;
                (*stage, *done, *total)
            })
        });
        if let Some((stage, done, total)) = current {
            self.count(stage, done, total);
        }
    }

    fn samples_done(&self, done: usize, total: usize) {
        self.count(Stage::Samples.name(), done, total);
    }

    fn notice(&self, message: &str) {
        self.with(|s| s.notices.push(message.to_owned()));
    }
}

/// Where the worker leaves the job's result.
#[derive(Default)]
struct Done {
    result: Mutex<Option<Result<Sliced, Error>>>,
    ready: Condvar,
}

impl Done {
    /// Waits up to `timeout` for the result.
    fn wait(&self, timeout: Duration) -> Option<Result<Sliced, Error>> {
        let guard = self.result.lock().unwrap_or_else(PoisonError::into_inner);
        let (mut guard, _) = self
            .ready
            .wait_timeout_while(guard, timeout, |r| r.is_none())
            .unwrap_or_else(PoisonError::into_inner);
        guard.take()
    }
}

/// Gives the recorded events to `callback` and the notices to `warnings.warn`.
fn deliver(
    py: Python<'_>,
    recorder: &Recorder,
    callback: Option<&Bound<'_, PyAny>>,
) -> PyResult<()> {
    let (events, notices) = recorder.take();
    for n in notices {
        crate::warn(py, &n)?;
    }
    if let Some(callback) = callback {
        for e in events {
            callback.call1((e.stage, e.done, e.total))?;
        }
    }
    Ok(())
}

/// Runs `job` as described in the module docs.
pub(crate) fn run(
    py: Python<'_>,
    job: Job,
    callback: Option<&Bound<'_, PyAny>>,
) -> PyResult<Sliced> {
    let token = CancelToken::new();
    let recorder = Arc::new(Recorder::default());
    let job = job
        .cancel_token(token.clone())
        .progress_shared(Arc::clone(&recorder) as Arc<dyn Progress + Send + Sync>);
    let done = Arc::new(Done::default());
    let worker = {
        let done = Arc::clone(&done);
        std::thread::Builder::new()
            .name("mlsslice-job".to_owned())
            .spawn(move || {
                let result = job.run();
                *done.result.lock().unwrap_or_else(PoisonError::into_inner) = Some(result);
                done.ready.notify_all();
            })
            .map_err(|e| PyRuntimeError::new_err(format!("cannot start the slicing thread: {e}")))?
    };
    // Stops the job and hands back `err`. The job checks the token between stages and
    // before every layer; a stage that checks none (building the surface of a large
    // cloud) is not waited for past STOP_WAIT: the worker then ends on its own, its
    // result dropped, and Python gets its KeyboardInterrupt at once.
    let stop = |err: PyErr| -> PyResult<Sliced> {
        token.cancel();
        py.detach(|| {
            let _ = done.wait(STOP_WAIT);
        });
        Err(err)
    };
    loop {
        let result = py.detach(|| done.wait(POLL));
        if let Err(e) = deliver(py, &recorder, callback) {
            return stop(e);
        }
        if let Some(result) = result {
            // The worker has nothing left to do but return.
            let _ = py.detach(|| worker.join());
            return result.map_err(|e| job_error(py, e));
        }
        if worker.is_finished() {
            return Err(PyRuntimeError::new_err(
                "the slicing thread stopped without a result (a bug: please report it)",
            ));
        }
        if let Err(e) = py.check_signals() {
            return stop(e);
        }
    }
}
