//! Loading and saving the parameters as TOML (`std` builds).

extern crate std;
use super::ControlParams;
use std::string::{String, ToString};

/// `assets/params.toml`, compiled in: the robot's parameters ([`ControlParams::robot`]).
const ROBOT_PARAMS_TOML: &str = include_str!("../../../../assets/params.toml");

impl ControlParams {
    /// The robot's control parameters, `assets/params.toml` (compiled in): the thesis's values
    /// ([`ControlParams::default`]) but five (four that the kneeling bow changes, and the
    /// temperature check before a bow), each documented
    /// in the file with the reason and what the thesis's value gives (README "The thesis's
    /// parameters"). What the CLI and the Python bindings use when no file is given. An error
    /// (a bad edit of the file before the build) names the file and the key.
    pub fn robot() -> Result<Self, String> {
        Self::from_toml(ROBOT_PARAMS_TOML).map_err(|e| std::format!("assets/params.toml: {e}"))
    }
    /// Parses TOML and validates it. Unknown keys and out-of-range values are errors
    /// whose message names the field. Keys that older files name otherwise load under their
    /// new names (`walk.min_peak` as `track.min_peak_at_rest`).
    pub fn from_toml(text: &str) -> Result<Self, String> {
        let p: ControlParams = match toml::from_str(text) {
            Ok(p) => p,
            Err(e) => {
                // an older file? with its renamed keys moved, it may parse; else the error stands
                let mut table: toml::Table = toml::from_str(text).map_err(|_| e.to_string())?;
                if !rename_legacy(&mut table)? {
                    return Err(e.to_string());
                }
                table.try_into().map_err(|e: toml::de::Error| e.to_string())?
            }
        };
        p.validate().map_err(|e| e.to_string())?;
        Ok(p)
    }
    /// Parses TOML whose keys are merged over those of `base` (a complete TOML text, e.g.
    /// `assets/params.toml`): a key present in `text` replaces the base's, tables merge key
    /// by key. The result is validated.
    pub fn from_toml_over(base: &str, text: &str) -> Result<Self, String> {
        let mut merged: toml::Table = toml::from_str(base).map_err(|e| std::format!("base: {e}"))?;
        let mut overlay: toml::Table = toml::from_str(text).map_err(|e| e.to_string())?;
        rename_legacy(&mut merged).map_err(|e| std::format!("base: {e}"))?;
        rename_legacy(&mut overlay)?;
        merge(&mut merged, overlay);
        let p: ControlParams = merged.try_into().map_err(|e: toml::de::Error| e.to_string())?;
        p.validate().map_err(|e| e.to_string())?;
        Ok(p)
    }
    /// Loads a TOML file (e.g. `assets/params.toml`). A file whose first key is
    /// `extends = "other.toml"` holds only the keys that differ from that file (a path
    /// relative to the file's folder), merged over it; chains of `extends` are followed
    /// (at most 8 deep).
    pub fn load(path: &std::path::Path) -> Result<Self, String> {
        let text = resolve(path, 0)?;
        Self::from_toml(&text).map_err(|e| std::format!("{}: {e}", path.display()))
    }
    /// The parameters as TOML.
    pub fn to_toml(&self) -> String {
        toml::to_string_pretty(self).unwrap_or_default()
    }
    /// Saves as TOML.
    pub fn save(&self, path: &std::path::Path) -> Result<(), String> {
        std::fs::write(path, self.to_toml()).map_err(|e| std::format!("{}: {e}", path.display()))
    }
}

/// Keys renamed since older parameter files were written, as (old table, old key, new table,
/// new key): `walk.min_peak` applies to the frames tracked at rest, not to the walk's.
const RENAMED: [(&str, &str, &str, &str); 1] = [("walk", "min_peak", "track", "min_peak_at_rest")];

/// Moves each key of [`RENAMED`] that `table` holds under its old name to its new one. Returns
/// whether any moved; an error when a file gives both names with different values, or the new
/// table is not a table.
fn rename_legacy(table: &mut toml::Table) -> Result<bool, String> {
    let mut moved = false;
    for (old_table, old_key, new_table, new_key) in RENAMED {
        let Some(value) =
            table.get_mut(old_table).and_then(toml::Value::as_table_mut).and_then(|t| t.remove(old_key))
        else {
            continue;
        };
        let new = table.entry(new_table).or_insert_with(|| toml::Value::Table(toml::Table::new()));
        let Some(new) = new.as_table_mut() else {
            return Err(std::format!("{new_table} must be a table"));
        };
        match new.get(new_key) {
            Some(v) if *v != value => {
                return Err(std::format!(
                "{old_table}.{old_key} (the former name of {new_table}.{new_key}) = {value} disagrees with \
                     {new_table}.{new_key} = {v}: give {new_table}.{new_key} alone"
            ))
            }
            Some(_) => {}
            None => {
                new.insert(new_key.into(), value);
            }
        }
        moved = true;
    }
    Ok(moved)
}

/// Merges `overlay` into `base`: tables key by key, any other value replaces.
fn merge(base: &mut toml::Table, overlay: toml::Table) {
    for (k, v) in overlay {
        match (base.get_mut(&k), v) {
            (Some(toml::Value::Table(b)), toml::Value::Table(o)) => merge(b, o),
            (_, v) => {
                base.insert(k, v);
            }
        }
    }
}

/// The complete TOML text of `path` with its `extends` chain merged in.
fn resolve(path: &std::path::Path, depth: usize) -> Result<String, String> {
    let text = std::fs::read_to_string(path).map_err(|e| std::format!("{}: {e}", path.display()))?;
    let mut table: toml::Table =
        toml::from_str(&text).map_err(|e| std::format!("{}: {e}", path.display()))?;
    let Some(parent) = table.remove("extends") else { return Ok(text) };
    let Some(parent) = parent.as_str() else {
        return Err(std::format!("{}: extends must be a file name (a string)", path.display()));
    };
    if depth >= 8 {
        return Err(std::format!("{}: extends is nested more than 8 deep", path.display()));
    }
    let dir = path.parent().unwrap_or_else(|| std::path::Path::new("."));
    let mut merged: toml::Table = toml::from_str(&resolve(&dir.join(parent), depth + 1)?)
        .map_err(|e| std::format!("{}: {e}", dir.join(parent).display()))?;
    rename_legacy(&mut merged).map_err(|e| std::format!("{}: {e}", dir.join(parent).display()))?;
    rename_legacy(&mut table).map_err(|e| std::format!("{}: {e}", path.display()))?;
    merge(&mut merged, table);
    Ok(toml::to_string(&merged).unwrap_or_default())
}
