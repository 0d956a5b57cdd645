//! Loading designs from the built-in set or from a TOML file.

use std::path::Path;

use super::{DesignError, DesignParams};

/// The built-in designs: (name, TOML text).
pub const BUILTIN: &[(&str, &str)] = &[
    (
        "ordinary",
        include_str!("../../assets/designs/ordinary.toml"),
    ),
    (
        "composite-gears",
        include_str!("../../assets/designs/composite-gears.toml"),
    ),
    (
        "lightweight",
        include_str!("../../assets/designs/lightweight.toml"),
    ),
];

/// The names of the built-in designs.
pub fn builtin_names() -> Vec<&'static str> {
    BUILTIN.iter().map(|(n, _)| *n).collect()
}

/// A checked design and where it came from.
#[derive(Debug, Clone, PartialEq)]
pub struct Design {
    /// Where the design came from: `built-in design ordinary` or the file path.
    pub origin: String,
    /// The parameters, validated.
    pub params: DesignParams,
}

impl Design {
    /// Parses and validates a design from TOML text; `origin` names it in errors.
    pub fn from_toml_str(text: &str, origin: &str) -> Result<Self, DesignError> {
        let params: DesignParams = toml::from_str(text).map_err(|e| DesignError::Parse {
            origin: origin.to_string(),
            message: describe_toml_error(text, &e),
        })?;
        Self::from_params(params, origin)
    }

    /// Validates parameters built in code.
    pub fn from_params(params: DesignParams, origin: &str) -> Result<Self, DesignError> {
        super::validate::validate(&params, origin)?;
        Ok(Self {
            origin: origin.to_string(),
            params,
        })
    }

    /// A built-in design by name.
    pub fn builtin(name: &str) -> Result<Self, DesignError> {
        let (_, text) = BUILTIN
            .iter()
            .find(|(n, _)| *n == name)
            .ok_or_else(|| DesignError::Unknown(name.to_string(), builtin_names().join(", ")))?;
        Self::from_toml_str(text, &format!("built-in design `{name}`"))
    }

    /// A design file.
    pub fn from_file(path: &Path) -> Result<Self, DesignError> {
        let text = std::fs::read_to_string(path).map_err(|source| DesignError::Read {
            path: path.to_path_buf(),
            source,
        })?;
        Self::from_toml_str(&text, &path.display().to_string())
    }

    /// A built-in name, or else a path to a file.
    pub fn resolve(name_or_path: &str) -> Result<Self, DesignError> {
        if BUILTIN.iter().any(|(n, _)| *n == name_or_path) {
            return Self::builtin(name_or_path);
        }
        let path = Path::new(name_or_path);
        if path.exists() {
            return Self::from_file(path);
        }
        Err(DesignError::Unknown(
            name_or_path.to_string(),
            builtin_names().join(", "),
        ))
    }

    /// The design's name.
    pub fn name(&self) -> &str {
        &self.params.name
    }

    /// The parameters as TOML text (a template for a new design file).
    pub fn to_toml(&self) -> String {
        toml::to_string(&self.params).unwrap_or_else(|e| format!("# cannot serialise: {e}"))
    }
}

/// The TOML error with `line L, column C` and the offending line.
fn describe_toml_error(text: &str, e: &toml::de::Error) -> String {
    let msg = e.message().trim().to_string();
    match e.span() {
        Some(span) => {
            let before = &text[..span.start.min(text.len())];
            let line = before.matches('\n').count() + 1;
            let col = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
            let src = text.lines().nth(line - 1).unwrap_or("").trim();
            format!("line {line}, column {col}: {msg}\n    | {src}")
        }
        None => msg,
    }
}
