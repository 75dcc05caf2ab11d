//! The progress display: one bar for the sweep, one spinner per running instance showing its
//! current stage and elapsed time. Drawn to standard error, hidden when it is not a terminal.

use std::io::IsTerminal;
use std::sync::{Arc, Mutex};
use std::time::Duration;

use indicatif::{MultiProgress, ProgressBar, ProgressDrawTarget, ProgressStyle};

/// The sweep-wide display.
pub(crate) struct Progress {
    multi: MultiProgress,
    total: ProgressBar,
}

impl Progress {
    pub(crate) fn new(instances: usize, enabled: bool) -> Progress {
        let target = if enabled && std::io::stderr().is_terminal() {
            ProgressDrawTarget::stderr()
        } else {
            ProgressDrawTarget::hidden()
        };
        let multi = MultiProgress::with_draw_target(target);
        let total = multi.add(ProgressBar::new(instances as u64));
        total.set_style(
            ProgressStyle::with_template(
                "sweep [{elapsed_precise}] {bar:30} {pos}/{len} instances",
            )
            .expect("static template"),
        );
        total.enable_steady_tick(Duration::from_millis(250));
        Progress { multi, total }
    }

    /// A spinner for one instance; dropped (cleared) when the instance ends.
    pub(crate) fn instance(&self, name: &str) -> Stage {
        let bar = self.multi.add(ProgressBar::new_spinner());
        bar.set_style(
            ProgressStyle::with_template("  {spinner} {prefix:12} {msg:24} {elapsed}")
                .expect("static template"),
        );
        bar.set_prefix(name.to_string());
        bar.enable_steady_tick(Duration::from_millis(250));
        Stage {
            current: Arc::new(Mutex::new("starting")),
            bar: Some(bar),
        }
    }

    pub(crate) fn finish_instance(&self, stage: &Stage) {
        if let Some(b) = &stage.bar {
            b.finish_and_clear();
            self.multi.remove(b);
        }
        self.total.inc(1);
    }

    pub(crate) fn finish(&self) {
        self.total.finish_and_clear();
    }
}

/// Where one instance is: the pipeline stage it runs now. Cheap to clone, shared with the
/// watchdog so a timeout can say in which stage it struck.
#[derive(Clone)]
pub struct Stage {
    current: Arc<Mutex<&'static str>>,
    bar: Option<ProgressBar>,
}

impl Stage {
    /// A stage tracker that draws nothing.
    pub fn silent() -> Stage {
        Stage {
            current: Arc::new(Mutex::new("starting")),
            bar: None,
        }
    }

    /// The instance enters `stage`.
    pub fn enter(&self, stage: &'static str) {
        if let Ok(mut c) = self.current.lock() {
            *c = stage;
        }
        if let Some(b) = &self.bar {
            b.set_message(stage);
        }
    }

    /// The stage the instance is in.
    pub fn current(&self) -> &'static str {
        self.current.lock().map_or("unknown", |c| *c)
    }
}
