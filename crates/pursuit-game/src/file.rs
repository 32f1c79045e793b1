//! Scenario files: TOML text parsed, the annotated template written, and files
//! loaded and saved atomically.

use std::fs;
use std::path::Path;

use crate::error::Error;
use crate::scenario::Scenario;

impl Scenario {
    /// Parses a scenario from TOML text. Unknown keys, wrong types and positions
    /// that are not two numbers are errors here; the values are checked by
    /// [`Scenario::check`] (or by [`PursuitGame::new`](crate::PursuitGame::new)).
    pub fn from_toml_str(text: &str) -> Result<Self, Error> {
        Ok(toml::from_str(text)?)
    }

    /// The scenario as a TOML template to edit: every set field, defaults included,
    /// each explained in a comment above it (with its default where it has one);
    /// the optional keys that are not set, commented out with their default or an
    /// example; and, in place of the evader's behaviour, the other behaviours with
    /// every field (the smart evader's with its defaults). It parses back to this
    /// scenario.
    pub fn to_toml(&self) -> Result<String, Error> {
        crate::template::template(self)
    }

    /// Reads and parses a TOML scenario file (see [`Scenario::from_toml_str`]; the
    /// values are checked by [`Scenario::check`]).
    pub fn load(path: impl AsRef<Path>) -> Result<Self, Error> {
        let path = path.as_ref();
        let text = fs::read_to_string(path).map_err(|source| Error::Io {
            path: path.to_path_buf(),
            source,
        })?;
        Self::from_toml_str(&text)
    }

    /// Checks the scenario and writes it as TOML ([`Scenario::to_toml`]),
    /// atomically: the text goes to a temporary file in the same directory, is
    /// flushed to disk, then renamed over `path`, so a reader never sees a
    /// half-written file and an invalid scenario writes nothing.
    pub fn save(&self, path: impl AsRef<Path>) -> Result<(), Error> {
        self.checked_speeds()?;
        let path = path.as_ref();
        skfacl_io::write_atomic(path, self.to_toml()?.as_bytes()).map_err(|source| Error::Io {
            path: path.to_path_buf(),
            source,
        })
    }
}
