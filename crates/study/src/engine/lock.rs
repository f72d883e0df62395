//! One writer per output folder: an exclusive advisory lock on
//! `DIR/.lock`, held for as long as the run (or merge) lives and released
//! by the operating system when the process ends, however it ends, so a
//! stale lock from a dead process never blocks. The file holds the PID of
//! the holder for the message a second process gets.

use std::fs::{File, OpenOptions, TryLockError};
use std::io::{Read, Seek, SeekFrom, Write};
use std::path::Path;

use crate::error::StudyError;

/// Name of the lock file inside an output folder.
pub(crate) const LOCK: &str = ".lock";

/// A held folder lock; dropping it releases the lock.
pub(crate) struct FolderLock {
    _file: File,
}

/// Creates `dir` if needed and takes its lock, or fails at once naming the
/// process that holds it.
pub(crate) fn acquire(dir: &Path) -> Result<FolderLock, StudyError> {
    std::fs::create_dir_all(dir).map_err(|e| StudyError::io(dir, e))?;
    let path = dir.join(LOCK);
    let mut file = OpenOptions::new()
        .read(true)
        .write(true)
        .create(true)
        .truncate(false)
        .open(&path)
        .map_err(|e| StudyError::io(&path, e))?;
    match file.try_lock() {
        Ok(()) => {}
        Err(TryLockError::WouldBlock) => {
            let mut holder = String::new();
            let _ = file.read_to_string(&mut holder);
            let holder = holder.trim();
            return Err(StudyError::Output {
                dir: dir.to_path_buf(),
                message: format!(
                    "is in use by another spamd process ({}): wait for it to end, or use another --out",
                    if holder.is_empty() {
                        "pid unknown".to_string()
                    } else {
                        format!("pid {holder}")
                    }
                ),
            });
        }
        Err(TryLockError::Error(e)) => return Err(StudyError::io(&path, e)),
    }
    let pid = std::process::id().to_string();
    file.set_len(0)
        .and_then(|()| file.seek(SeekFrom::Start(0)))
        .and_then(|_| file.write_all(pid.as_bytes()))
        .map_err(|e| StudyError::io(&path, e))?;
    Ok(FolderLock { _file: file })
}
