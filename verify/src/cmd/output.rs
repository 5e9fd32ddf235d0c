//! Output files, shared by every subcommand: nothing lost, nothing half-written, nothing twice.
//!
//! The rules (issue 18):
//! - an existing file is never destroyed unless it is then written completely: every file is written
//!   to a temporary file in the same directory and renamed over the target ([`write_atomic`]), so a
//!   failure (an unwritable second output, a full disk, a crash) leaves the old file as it was;
//! - the outputs of one command are planned before the work starts ([`Outputs::plan`]): parent
//!   directories are created (the README's `--json out/audit.json` works on a fresh checkout), the
//!   directory is checked writable, and the same file named twice — also through different spellings
//!   (`out/a.json`, `./out/../out/a.json`, a symlinked directory) — is refused;
//! - `-` names stdout ([`Target`]).

use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use super::CliError;

/// Where one output goes: stdout (`-`) or a file.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Target {
    /// Standard output.
    Stdout,
    /// A file (planned: parent created, writable, not named twice).
    File(PathBuf),
}

impl Target {
    /// Writes `text` to the target: printed on stdout, or atomically to the file.
    pub fn write(&self, text: &str) -> Result<(), CliError> {
        match self {
            Target::Stdout => {
                print!("{text}");
                Ok(())
            }
            Target::File(p) => write_atomic(p, text.as_bytes()),
        }
    }

    /// True for stdout.
    pub fn is_stdout(&self) -> bool {
        matches!(self, Target::Stdout)
    }
}

/// The files one command will write, registered before the work starts.
#[derive(Debug, Default)]
pub struct Outputs {
    planned: Vec<(String, PathBuf)>,
}

/// The I/O error of `path`, one line.
pub fn io_error(path: &Path, e: &std::io::Error) -> CliError {
    CliError::Io {
        path: path.display().to_string(),
        message: e.to_string(),
    }
}

impl Outputs {
    /// No outputs yet.
    pub fn new() -> Self {
        Self::default()
    }

    /// Plans the output `path` given by `flag` (`-` is stdout): creates the parent directories,
    /// refuses a directory, a second flag naming the same file, or an unwritable directory. Nothing
    /// is written or truncated.
    pub fn plan(&mut self, flag: &str, path: &Path) -> Result<Target, CliError> {
        if path.as_os_str() == "-" {
            if let Some((other, _)) = self.planned.iter().find(|(_, p)| p.as_os_str() == "-") {
                return Err(CliError::input(
                    flag,
                    format!("stdout (-) is already the output of {other}"),
                ));
            }
            self.planned.push((flag.to_string(), PathBuf::from("-")));
            return Ok(Target::Stdout);
        }
        let canonical = prepare_file(path)?;
        if let Some((other, _)) = self.planned.iter().find(|(_, p)| *p == canonical) {
            return Err(CliError::input(
                flag,
                format!(
                    "{} is the same file as the output of {other}; give each output its own file",
                    path.display()
                ),
            ));
        }
        self.planned.push((flag.to_string(), canonical));
        Ok(Target::File(path.to_path_buf()))
    }

    /// Plans an output directory: created (with its parents) and checked writable now. Files in it
    /// are written with [`write_atomic`].
    pub fn plan_dir(&mut self, flag: &str, dir: &Path) -> Result<PathBuf, CliError> {
        let _ = flag;
        ensure_dir(dir)?;
        check_writable(dir)?;
        Ok(dir.to_path_buf())
    }
}

/// Creates `dir` and its parents.
pub fn ensure_dir(dir: &Path) -> Result<(), CliError> {
    std::fs::create_dir_all(dir).map_err(|e| io_error(dir, &e))
}

/// The parent of a file path ("." for a bare name).
fn parent_of(path: &Path) -> &Path {
    match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    }
}

/// Creates the parent directories of `path`, checks it is not a directory and that its directory
/// is writable; returns the canonical spelling (canonical parent + file name) that identifies it.
fn prepare_file(path: &Path) -> Result<PathBuf, CliError> {
    let Some(name) = path.file_name() else {
        return Err(CliError::Io {
            path: path.display().to_string(),
            message: "is not a file name".into(),
        });
    };
    if path.is_dir() {
        return Err(CliError::Io {
            path: path.display().to_string(),
            message: "is a directory, not a file".into(),
        });
    }
    let parent = parent_of(path);
    // Errors name the path given, not its parent (the user typed the path).
    std::fs::create_dir_all(parent).map_err(|e| io_error(path, &e))?;
    check_writable(parent).map_err(|e| match e {
        CliError::Io { message, .. } => CliError::Io {
            path: path.display().to_string(),
            message,
        },
        other => other,
    })?;
    let dir = parent.canonicalize().map_err(|e| io_error(parent, &e))?;
    // A symlink to a file elsewhere is the file it points at.
    let joined = dir.join(name);
    Ok(joined.canonicalize().unwrap_or(joined))
}

static COUNTER: AtomicU64 = AtomicU64::new(0);

fn temp_path(path: &Path) -> PathBuf {
    let name = path
        .file_name()
        .map_or_else(|| "out".into(), |n| n.to_string_lossy().into_owned());
    let k = COUNTER.fetch_add(1, Ordering::Relaxed);
    parent_of(path).join(format!(".{name}.{}-{k}.tmp", std::process::id()))
}

/// Checks that files can be created in `dir` (creates and removes an empty temporary file).
pub fn check_writable(dir: &Path) -> Result<(), CliError> {
    let probe = temp_path(&dir.join("probe"));
    std::fs::File::create(&probe).map_err(|e| io_error(dir, &e))?;
    let _ = std::fs::remove_file(&probe);
    Ok(())
}

/// Writes `bytes` to `path` completely or not at all: a temporary file in the same directory,
/// flushed, then renamed over `path`. The parent directories are created.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), CliError> {
    write_atomic_with(path, |w| w.write_all(bytes))
}

/// [`write_atomic`] for a writer-driven producer (a CSV streamed row by row).
pub fn write_atomic_with<F>(path: &Path, produce: F) -> Result<(), CliError>
where
    F: FnOnce(&mut std::io::BufWriter<std::fs::File>) -> std::io::Result<()>,
{
    ensure_dir(parent_of(path))?;
    let tmp = temp_path(path);
    let result = (|| {
        let file = std::fs::File::create(&tmp)?;
        let mut w = std::io::BufWriter::new(file);
        produce(&mut w)?;
        w.flush()?;
        w.get_ref().sync_all()?;
        drop(w);
        std::fs::rename(&tmp, path)
    })();
    result.map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        io_error(path, &e)
    })
}

pub use crate::labels::escape_controls;

#[cfg(test)]
mod tests {
    use super::*;

    fn tmp(tag: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("hoverproof-out-{tag}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    #[test]
    fn a_failed_write_keeps_the_old_file() {
        let d = tmp("keep");
        let keep = d.join("keep.json");
        std::fs::write(&keep, "old").unwrap();
        let mut o = Outputs::new();
        assert!(o.plan("--json", &keep).is_ok());
        assert!(o.plan("--markdown", Path::new("/proc/nope/x.md")).is_err());
        assert_eq!(
            std::fs::read_to_string(&keep).unwrap(),
            "old",
            "planning truncates nothing"
        );
        write_atomic(&keep, b"new").unwrap();
        assert_eq!(std::fs::read_to_string(&keep).unwrap(), "new");
        let names: Vec<_> = std::fs::read_dir(&d)
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(names.len(), 1, "no temporary file left behind: {names:?}");
        std::fs::remove_dir_all(&d).ok();
    }

    #[test]
    fn the_same_file_twice_is_refused_in_any_spelling() {
        let d = tmp("twice");
        let a = d.join("r.json");
        let b = d.join("sub").join("..").join("r.json");
        let mut o = Outputs::new();
        o.plan("--json", &a).unwrap();
        let e = o.plan("--markdown", &b).unwrap_err();
        assert!(
            e.to_string().contains("--markdown") && e.to_string().contains("--json"),
            "{e}"
        );
        // Negative control: two different files are fine.
        o.plan("--markdown", &d.join("r.md")).unwrap();
        std::fs::remove_dir_all(&d).ok();
    }

    #[test]
    fn parents_are_created_and_stdout_is_dash() {
        let d = tmp("parents");
        let p = d.join("out").join("deep").join("a.json");
        let mut o = Outputs::new();
        assert_eq!(o.plan("--json", &p).unwrap(), Target::File(p.clone()));
        assert!(p.parent().unwrap().is_dir());
        assert_eq!(o.plan("--x", Path::new("-")).unwrap(), Target::Stdout);
        assert!(o.plan("--y", Path::new("-")).is_err(), "stdout only once");
        std::fs::remove_dir_all(&d).ok();
    }

    #[test]
    fn control_characters_are_escaped() {
        assert_eq!(escape_controls("a\u{1b}[2Jb\n"), "a\\u{1b}[2Jb\\n");
        assert_eq!(escape_controls("quadrotor 𝒞"), "quadrotor 𝒞");
    }
}
