//! The progress bar on stderr (only when it is a terminal), fed by the library's
//! [`mls_slicer::Progress`] reports.

use mls_slicer::{Progress, Stage};

/// A progress bar on stderr (only when it is a terminal): a ticking spinner with the
/// elapsed time through every stage (reading, the surface with its normals, planning), and
/// a count where the stage has one (surface samples, layers).
pub struct Bar {
    /// The bar, when one is shown.
    pub bar: Option<indicatif::ProgressBar>,
    /// Whether notices (warnings found during the run) are printed.
    notices: bool,
}

impl Bar {
    /// A bar when `show`, else a silent one; notices printed when `notices`.
    pub fn new(show: bool, notices: bool) -> Self {
        Self {
            notices,
            bar: show.then(|| {
                let bar = indicatif::ProgressBar::new(0);
                bar.set_style(Self::style(false));
                // Redraw (spinner, elapsed time) during stages that report no count.
                bar.enable_steady_tick(std::time::Duration::from_millis(250));
                bar
            }),
        }
    }

    /// The look of a stage with a count (a bar, done/total) or without (a spinner).
    fn style(counted: bool) -> indicatif::ProgressStyle {
        let template = if counted {
            "{spinner} {msg:32} [{bar:30}] {pos}/{len} {elapsed_precise}"
        } else {
            "{spinner} {msg:32} {elapsed_precise}"
        };
        indicatif::ProgressStyle::with_template(template)
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar())
            .progress_chars("=> ")
    }

    /// A stage without a count begins.
    pub fn message(&self, message: &'static str) {
        if let Some(bar) = &self.bar {
            bar.set_style(Self::style(false));
            bar.set_length(0);
            bar.set_position(0);
            bar.set_message(message);
        }
    }

    /// A stage counting to `total` begins.
    fn counted(&self, message: &'static str, total: usize) {
        if let Some(bar) = &self.bar {
            bar.set_style(Self::style(true));
            bar.set_length(total as u64);
            bar.set_position(0);
            bar.set_message(message);
        }
    }
}

impl Drop for Bar {
    /// Clears the bar on every way out, errors included, so a message is not drawn over.
    fn drop(&mut self) {
        if let Some(bar) = &self.bar {
            bar.finish_and_clear();
        }
    }
}

impl Progress for Bar {
    fn stage(&self, stage: Stage) {
        match stage {
            Stage::Read => self.message("reading the input"),
            Stage::Surface {
                estimating_normals: false,
            } => self.message("indexing the points"),
            Stage::Surface {
                estimating_normals: true,
            } => self.message("indexing, estimating normals"),
            Stage::Process => self.message("making toolpaths"),
            Stage::Samples => self.message("sampling the surface"),
            Stage::Plan => self.message("planning layers"),
            Stage::Contours { total } => self.counted("tracing contours (layers)", total),
            Stage::Measure { total } => {
                self.counted("measuring layers against the surface (layers)", total);
            }
            _ => self.message("working"),
        }
    }

    fn notice(&self, message: &str) {
        if self.notices {
            match &self.bar {
                Some(bar) => bar.suspend(|| eprintln_notice(message)),
                None => eprintln_notice(message),
            }
        }
    }

    fn layer_done(&self) {
        if let Some(bar) = &self.bar {
            bar.inc(1);
        }
    }

    fn samples_done(&self, done: usize, total: usize) {
        if let Some(bar) = &self.bar {
            if bar.length() != Some(total as u64) {
                self.counted("sampling the surface (samples)", total);
            }
            // Reports from several threads may arrive out of order: never step back.
            if done as u64 > bar.position() {
                bar.set_position(done as u64);
            }
        }
    }
}

/// Prints a notice on stderr.
fn eprintln_notice(message: &str) {
    #[allow(clippy::print_stderr)] // a warning for the person at the terminal
    {
        eprintln!("{message}");
    }
}
