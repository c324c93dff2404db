//! Debounced watching of the pipeline's directories (those of the pipeline file, of every file it
//! extends, and of its shaders).

use notify_debouncer_full::notify::{RecommendedWatcher, RecursiveMode};
use notify_debouncer_full::{DebounceEventResult, Debouncer, RecommendedCache, new_debouncer};
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::time::Duration;

/// Edits closer together than this become one reload (editors write a file in several steps).
pub const DEBOUNCE: Duration = Duration::from_millis(150);

pub struct Watch {
    debouncer: Debouncer<RecommendedWatcher, RecommendedCache>,
    dirs: BTreeSet<PathBuf>,
}

/// Whether a change to `path` can change the pipeline: RON and WGSL files.
pub fn relevant(path: &Path) -> bool {
    matches!(
        path.extension().and_then(|e| e.to_str()),
        Some("ron" | "wgsl")
    )
}

impl Watch {
    /// Calls `on_change` (on the watcher's thread) with the changed pipeline files.
    pub fn new(
        on_change: impl Fn(Vec<PathBuf>) + Send + 'static,
    ) -> Result<Watch, notify_debouncer_full::notify::Error> {
        let debouncer =
            new_debouncer(
                DEBOUNCE,
                None,
                move |result: DebounceEventResult| match result {
                    Ok(events) => {
                        let paths: BTreeSet<PathBuf> = events
                            .iter()
                            .filter(|e| !e.kind.is_access())
                            .flat_map(|e| e.paths.iter().cloned())
                            .filter(|p| relevant(p))
                            .collect();
                        if !paths.is_empty() {
                            on_change(paths.into_iter().collect());
                        }
                    }
                    Err(errors) => {
                        for e in errors {
                            eprintln!("warning: file watcher: {e}");
                        }
                    }
                },
            )?;
        Ok(Watch {
            debouncer,
            dirs: BTreeSet::new(),
        })
    }

    /// Watches exactly `dirs` (non-recursively) from now on.
    pub fn set_dirs(&mut self, dirs: BTreeSet<PathBuf>) {
        for gone in self.dirs.difference(&dirs) {
            let _ = self.debouncer.unwatch(gone);
        }
        for new in dirs.difference(&self.dirs) {
            if let Err(e) = self.debouncer.watch(new, RecursiveMode::NonRecursive) {
                eprintln!("warning: cannot watch {}: {e}", new.display());
            }
        }
        self.dirs = dirs;
    }
}
