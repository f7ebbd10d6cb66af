//! Reading the files a run is given (scenarios, records, peer JSON, shard tables): regular files
//! only, never more than a stated number of bytes, so a FIFO cannot block a run and `/dev/zero`
//! cannot exhaust memory.

use std::io::Read;
use std::path::Path;

/// Largest input file read, bytes (about 20 million samples of text): a larger file is refused,
/// and the limit holds while reading, whatever the file system says about the size.
pub const MAX_INPUT_BYTES: u64 = 256 << 20;

/// Why an input file was not read; displayed as the end of a sentence that starts with the
/// file's name (`scenario.toml: is not a regular file (a folder): give a file`).
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ReadError {
    /// The file could not be opened or read.
    #[error("cannot read: {0}")]
    Io(#[from] std::io::Error),
    /// A folder, a named pipe, a device or a socket.
    #[error("is not a regular file ({0}): give a file")]
    NotRegular(&'static str),
    /// More bytes than the limit (counted while reading).
    #[error("the file is {} MiB or more, above the {} MiB limit for an input file", .bytes >> 20, .limit >> 20)]
    TooLarge {
        /// Bytes found (at least), B.
        bytes: u64,
        /// The limit, B.
        limit: u64,
    },
    /// Not valid UTF-8.
    #[error("is not a text file (not valid UTF-8)")]
    NotText,
}

/// The message, for callers that add the file's name to it.
impl From<ReadError> for String {
    fn from(e: ReadError) -> Self {
        e.to_string()
    }
}

/// The bytes of `path`, refused when it is not a regular file or holds more than `limit` bytes.
pub fn read_limited(path: &Path, limit: u64) -> Result<Vec<u8>, ReadError> {
    let meta = std::fs::metadata(path)?;
    if !meta.is_file() {
        return Err(ReadError::NotRegular(file_type_name(&meta)));
    }
    if meta.len() > limit {
        return Err(ReadError::TooLarge { bytes: meta.len(), limit });
    }
    let file = std::fs::File::open(path)?;
    let mut bytes = Vec::with_capacity(meta.len() as usize);
    file.take(limit + 1).read_to_end(&mut bytes)?;
    if bytes.len() as u64 > limit {
        return Err(ReadError::TooLarge { bytes: bytes.len() as u64, limit });
    }
    Ok(bytes)
}

/// The text of `path` (UTF-8, byte-order mark kept), with the checks of [`read_limited`].
pub fn read_text(path: &Path, limit: u64) -> Result<String, ReadError> {
    String::from_utf8(read_limited(path, limit)?).map_err(|_| ReadError::NotText)
}

fn file_type_name(meta: &std::fs::Metadata) -> &'static str {
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        let t = meta.file_type();
        if t.is_fifo() {
            return "a named pipe";
        }
        if t.is_char_device() || t.is_block_device() {
            return "a device";
        }
        if t.is_socket() {
            return "a socket";
        }
    }
    if meta.is_dir() {
        "a folder"
    } else {
        "not a regular file"
    }
}
