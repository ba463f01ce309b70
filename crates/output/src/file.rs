//! [`OutputFile`]: one file of a command's output, rendered in memory before anything is
//! written, so that a study can return its files and the caller (the command line, the
//! reproduction) only writes them.

/// One output file: its name within the output directory and its contents.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct OutputFile {
    /// File name, for example `robustness.json` or `envelope-nominal.svg`.
    pub name: String,
    /// The file's text.
    pub contents: String,
}

impl OutputFile {
    /// The file `name` with the text `contents`.
    pub fn new(name: impl Into<String>, contents: String) -> Self {
        Self {
            name: name.into(),
            contents,
        }
    }
}
