//! A printer profile as PrusaSlicer exports it (`File → Export → Export Config`, or the
//! `.ini` of a bundle's printer): the `key = value` lines, read into
//! [`MachineSettings`] and the start and end scripts, so a printer already set up there
//! works here ([`PrusaConfig`]).
//!
//! What is read, by PrusaSlicer's key: `nozzle_diameter`, `filament_diameter`,
//! `bed_shape` (its extent), `temperature`, `bed_temperature`, `first_layer_height`,
//! `perimeters`, `fill_density`, `fill_angle`, `top_solid_min_thickness`,
//! `bottom_solid_min_thickness` (or `top_solid_layers` / `bottom_solid_layers` ×
//! `layer_height`), `skirts`, `skirt_distance`, `brim_width`, `perimeter_speed`,
//! `first_layer_speed`, `travel_speed`, `retract_length`, `retract_speed`,
//! `extrusion_width`, `gcode_resolution`, `seam_position`, `infill_overlap`,
//! `machine_max_acceleration_extruding`, `min_layer_height`/`max_layer_height` and
//! `z_step` aside (the layer limits stay the process's), `start_gcode`, `end_gcode`.
//! A per-extruder list (`0.4,0.4`) gives its first value; `%` values are read relative to
//! what PrusaSlicer reads them against (`first_layer_height` to `layer_height`,
//! `extrusion_width` and `infill_overlap` to the nozzle and the width, `first_layer_speed`
//! to `perimeter_speed`). Every other key is listed in [`PrusaConfig::ignored`], never an
//! error.
//!
//! Scripts: PrusaSlicer's placeholders `[key]`, `{key}`, `{key[0]}` (and the legacy
//! `[key_0]`) become this crate's where they mean the same (`temperature`,
//! `first_layer_temperature` → `{temperature}`, `bed_temperature` → `{bed_temperature}`,
//! `layer_z`'s `max_layer_z` → `{max_z}`, `total_layer_count` → `{layer_count}`, …), so a
//! flag that changes the value changes the script; a key the file itself sets is written
//! as its value (`[printer_model]` → `MK3S`). A script with anything else in braces (an
//! `{if …}`, an expression) cannot be run here: it is left out, the default script is
//! used, and [`PrusaConfig::unusable_scripts`] says why.

use std::collections::BTreeMap;

use mls_core::Real;

use crate::output::GcodeTemplate;
use crate::process::Seam;
use crate::settings::MachineSettings;

/// Why a config file was refused: only what cannot be a PrusaSlicer config at all (a
/// line that is no `key = value`, a value that is not the number its key takes).
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum ConfigError {
    /// A line that is neither a `key = value` pair, a `#`/`;` comment, a `[section]` nor
    /// blank.
    #[error("line {line}: expected `key = value` (as PrusaSlicer exports), found {text:?}")]
    NotKeyValue {
        /// 1-based line.
        line: usize,
        /// The line, cut to 80 characters.
        text: String,
    },
    /// A key read here whose value is not what it takes.
    #[error("line {line}: {key} = {value:?}: expected {expected}")]
    BadValue {
        /// 1-based line.
        line: usize,
        /// The key.
        key: String,
        /// Its value.
        value: String,
        /// What it takes.
        expected: &'static str,
    },
}

/// A PrusaSlicer config read: the machine settings it sets, its scripts, and what it holds
/// that has no meaning here.
#[derive(Debug, Clone, Default)]
#[non_exhaustive]
pub struct PrusaConfig {
    /// The settings it sets (the rest `None`: the process's defaults, or a flag's).
    pub machine: MachineSettings,
    /// Its `start_gcode`, as a template of this crate's placeholders.
    pub start_gcode: Option<GcodeTemplate>,
    /// Its `end_gcode`, likewise.
    pub end_gcode: Option<GcodeTemplate>,
    /// Keys with no meaning here (neither read nor a script's placeholder), in the file's
    /// order.
    pub ignored: Vec<String>,
    /// Scripts that could not be used (`start_gcode: {if …} on line 3`), the default
    /// script taking their place.
    pub unusable_scripts: Vec<String>,
}

/// The keys read (the rest are [`PrusaConfig::ignored`]).
const READ: [&str; 30] = [
    "nozzle_diameter",
    "filament_diameter",
    "bed_shape",
    "temperature",
    "bed_temperature",
    "first_layer_height",
    "layer_height",
    "perimeters",
    "fill_density",
    "fill_angle",
    "top_solid_min_thickness",
    "bottom_solid_min_thickness",
    "top_solid_layers",
    "bottom_solid_layers",
    "skirts",
    "skirt_distance",
    "brim_width",
    "perimeter_speed",
    "first_layer_speed",
    "travel_speed",
    "retract_length",
    "retract_speed",
    "extrusion_width",
    "perimeter_extrusion_width",
    "gcode_resolution",
    "seam_position",
    "infill_overlap",
    "machine_max_acceleration_extruding",
    "start_gcode",
    "end_gcode",
];

/// PrusaSlicer's script placeholders and this crate's of the same meaning.
const PLACEHOLDER_NAMES: [(&str, &str); 17] = [
    ("temperature", "temperature"),
    ("first_layer_temperature", "temperature"),
    ("bed_temperature", "bed_temperature"),
    ("first_layer_bed_temperature", "bed_temperature"),
    ("first_layer_height", "first_layer_height"),
    ("first_layer_speed", "first_layer_speed"),
    ("nozzle_diameter", "nozzle_diameter"),
    ("filament_diameter", "filament_diameter"),
    ("extrusion_width", "line_width"),
    ("total_layer_count", "layer_count"),
    ("max_layer_z", "max_z"),
    ("max_print_height", "max_z"),
    ("perimeter_speed", "print_speed"),
    ("travel_speed", "travel_speed"),
    ("retract_length", "retract"),
    ("print_bed_max_x", "bed_x"),
    ("print_bed_max_y", "bed_y"),
];

impl PrusaConfig {
    /// Reads a config's text.
    ///
    /// # Errors
    /// [`ConfigError`] for a line that is no `key = value`, or a value read here that is
    /// not a number (or list, or percentage) its key takes.
    pub fn parse(text: &str) -> Result<Self, ConfigError> {
        let mut values: BTreeMap<String, (usize, String)> = BTreeMap::new();
        let mut order = Vec::new();
        for (i, raw) in text.lines().enumerate() {
            let line = raw.trim();
            if line.is_empty() || line.starts_with('#') || line.starts_with(';') {
                continue;
            }
            if line.starts_with('[') && line.ends_with(']') {
                // A bundle's section header ([printer:…]): its keys read the same.
                continue;
            }
            let Some((key, value)) = line.split_once('=') else {
                return Err(ConfigError::NotKeyValue {
                    line: i + 1,
                    text: line.chars().take(80).collect(),
                });
            };
            let key = key.trim();
            if key.is_empty() || !key.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
                return Err(ConfigError::NotKeyValue {
                    line: i + 1,
                    text: line.chars().take(80).collect(),
                });
            }
            if !values.contains_key(key) {
                order.push(key.to_string());
            }
            values.insert(key.to_string(), (i + 1, value.trim().to_string()));
        }
        let mut c = PrusaConfig::default();
        let r = Reader { values: &values };
        let m = &mut c.machine;
        m.nozzle = r.number("nozzle_diameter")?;
        m.filament = r.number("filament_diameter")?;
        m.bed = r.bed()?;
        m.temperature = r.number("temperature")?;
        m.bed_temperature = r.number("bed_temperature")?;
        let layer_height = r.number("layer_height")?;
        m.first_layer_height = r.relative("first_layer_height", layer_height)?;
        m.perimeters = r.count("perimeters")?;
        m.infill = r.fraction("fill_density")?;
        m.infill_angle = r.number("fill_angle")?;
        m.top_thickness = r.skin("top", layer_height)?;
        m.bottom_thickness = r.skin("bottom", layer_height)?;
        m.skirt_loops = r.count("skirts")?;
        m.skirt_distance = r.number("skirt_distance")?;
        m.brim_width = r.number("brim_width")?;
        let perimeter_speed = r.number("perimeter_speed")?;
        m.print_speed = perimeter_speed;
        m.first_layer_speed = r.relative("first_layer_speed", perimeter_speed)?;
        m.travel_speed = r.number("travel_speed")?;
        m.retract = r.number("retract_length")?;
        m.retract_speed = r.number("retract_speed")?;
        // 0 is PrusaSlicer's "automatic": this crate's default then.
        let width = match r.relative("perimeter_extrusion_width", m.nozzle)? {
            Some(w) if w > 0.0 => Some(w),
            _ => r.relative("extrusion_width", m.nozzle)?,
        };
        m.line_width = width.filter(|&w| w > 0.0);
        m.resolution = r.number("gcode_resolution")?;
        m.seam = r.seam()?;
        m.infill_overlap = r.overlap(m.line_width)?;
        m.acceleration = r.number("machine_max_acceleration_extruding")?;
        let mut used = Vec::new();
        for (key, slot) in [("start_gcode", 0), ("end_gcode", 1)] {
            let Some((line, text)) = values.get(key) else {
                continue;
            };
            match script(text, &values, &mut used) {
                Ok(t) if slot == 0 => c.start_gcode = Some(t),
                Ok(t) => c.end_gcode = Some(t),
                Err(why) => c
                    .unusable_scripts
                    .push(format!("{key} (line {line}): {why}")),
            }
        }
        c.ignored = order
            .into_iter()
            .filter(|k| !READ.contains(&k.as_str()) && !used.contains(k))
            .collect();
        Ok(c)
    }

    /// Reads the config file at `path` (a regular file of at most 4 MiB).
    ///
    /// # Errors
    /// [`crate::Error::Io`] where it cannot be read, [`crate::Error::Format`] naming the
    /// file and the line where it is no PrusaSlicer config.
    pub fn read(path: &std::path::Path) -> Result<Self, crate::Error> {
        const MAX_BYTES: u64 = 4 << 20;
        let io = |source| crate::Error::Io {
            path: path.to_path_buf(),
            source,
        };
        let meta = std::fs::metadata(path).map_err(io)?;
        if !meta.is_file() || meta.len() > MAX_BYTES {
            return Err(crate::Error::Format {
                message: format!(
                    "{}: a config must be a regular file of at most 4 MiB (PrusaSlicer's are a few tens of kB)",
                    path.display()
                )
                .into(),
            });
        }
        let bytes = std::fs::read(path).map_err(io)?;
        let text = String::from_utf8_lossy(&bytes);
        Self::parse(&text).map_err(|e| crate::Error::Format {
            message: format!("{}: {e}", path.display()).into(),
        })
    }

    /// The one warning of what was left out, or `None` when everything was used.
    #[must_use]
    pub fn warning(&self) -> Option<String> {
        let mut parts = Vec::new();
        if !self.ignored.is_empty() {
            parts.push(format!(
                "{} key(s) with no meaning here were ignored: {}",
                self.ignored.len(),
                self.ignored.join(", ")
            ));
        }
        for s in &self.unusable_scripts {
            parts.push(format!("{s}; the default script is used"));
        }
        (!parts.is_empty()).then(|| parts.join("; "))
    }
}

/// Typed reads of the config's values.
struct Reader<'a> {
    values: &'a BTreeMap<String, (usize, String)>,
}

impl Reader<'_> {
    fn bad(&self, key: &str, expected: &'static str) -> ConfigError {
        let (line, value) = self.values.get(key).cloned().unwrap_or_default();
        ConfigError::BadValue {
            line,
            key: key.to_string(),
            value,
            expected,
        }
    }

    /// The first of a comma list, trimmed; `None` when absent or empty.
    fn first(&self, key: &str) -> Option<&str> {
        let (_, v) = self.values.get(key)?;
        let first = v.split(',').next().unwrap_or("").trim();
        (!first.is_empty() && first != "nil").then_some(first)
    }

    /// The first value of `key` as a number or a percentage (`20%`), or the error saying
    /// it must be `expected`.
    fn value(&self, key: &str, expected: &'static str) -> Result<Option<Value>, ConfigError> {
        let Some(v) = self.first(key) else {
            return Ok(None);
        };
        let (text, percent) = match v.strip_suffix('%') {
            Some(p) => (p.trim(), true),
            None => (v, false),
        };
        let x = text
            .parse::<Real>()
            .ok()
            .filter(|x| x.is_finite())
            .ok_or_else(|| self.bad(key, expected))?;
        Ok(Some(if percent {
            Value::Percent(x)
        } else {
            Value::Number(x)
        }))
    }

    fn number(&self, key: &str) -> Result<Option<Real>, ConfigError> {
        match self.value(key, "a number")? {
            Some(Value::Number(x)) => Ok(Some(x)),
            Some(Value::Percent(_)) => Err(self.bad(key, "a number")),
            None => Ok(None),
        }
    }

    fn count(&self, key: &str) -> Result<Option<usize>, ConfigError> {
        self.first(key)
            .map(|v| {
                v.parse::<usize>()
                    .map_err(|_| self.bad(key, "a whole number ≥ 0"))
            })
            .transpose()
    }

    /// A number, or a percentage of `base` (`None` without a base: left out).
    fn relative(&self, key: &str, base: Option<Real>) -> Result<Option<Real>, ConfigError> {
        Ok(match self.value(key, "a number or a percentage")? {
            Some(Value::Number(x)) => Some(x),
            Some(Value::Percent(p)) => base.map(|b| b * p / 100.0),
            None => None,
        })
    }

    /// `fill_density`: `20%` or `0.2`.
    fn fraction(&self, key: &str) -> Result<Option<Real>, ConfigError> {
        Ok(
            match self.value(key, "a percentage such as 20% (or a fraction)")? {
                Some(Value::Number(x)) => Some(x),
                Some(Value::Percent(p)) => Some(p / 100.0),
                None => None,
            },
        )
    }

    /// A skin's thickness: `*_solid_min_thickness`, else `*_solid_layers × layer_height`,
    /// the larger where both are set (PrusaSlicer's rule).
    fn skin(&self, side: &str, layer_height: Option<Real>) -> Result<Option<Real>, ConfigError> {
        let min = self.number(&format!("{side}_solid_min_thickness"))?;
        let layers = self.count(&format!("{side}_solid_layers"))?;
        #[expect(clippy::cast_precision_loss, reason = "a handful of layers")]
        let by_layers = layers.zip(layer_height).map(|(n, h)| n as Real * h);
        Ok(match (min, by_layers) {
            (Some(a), Some(b)) => Some(a.max(b)),
            (a, b) => a.or(b),
        })
    }

    /// `bed_shape = 0x0,250x0,250x210,0x210`: the extent of the points.
    fn bed(&self) -> Result<Option<[Real; 2]>, ConfigError> {
        let Some((_, v)) = self.values.get("bed_shape") else {
            return Ok(None);
        };
        let mut lo = [Real::INFINITY; 2];
        let mut hi = [Real::NEG_INFINITY; 2];
        for p in v.split(',').map(str::trim).filter(|p| !p.is_empty()) {
            let (x, y) = p.split_once('x').ok_or_else(|| {
                self.bad("bed_shape", "corners XxY, such as 0x0,250x0,250x210,0x210")
            })?;
            let num = |s: &str| {
                s.trim()
                    .parse::<Real>()
                    .ok()
                    .filter(|x| x.is_finite())
                    .ok_or_else(|| {
                        self.bad("bed_shape", "corners XxY, such as 0x0,250x0,250x210,0x210")
                    })
            };
            let (x, y) = (num(x)?, num(y)?);
            lo = [lo[0].min(x), lo[1].min(y)];
            hi = [hi[0].max(x), hi[1].max(y)];
        }
        Ok((hi[0] > lo[0] && hi[1] > lo[1]).then(|| [hi[0] - lo[0], hi[1] - lo[1]]))
    }

    fn seam(&self) -> Result<Option<Seam>, ConfigError> {
        self.first("seam_position")
            .map(|v| match v {
                "aligned" => Ok(Seam::Aligned),
                "nearest" => Ok(Seam::Nearest),
                "rear" => Ok(Seam::Rear),
                "random" => Ok(Seam::Random),
                _ => Err(self.bad("seam_position", "aligned, nearest, rear or random")),
            })
            .transpose()
    }

    /// `infill_overlap`: mm, or a percentage of the line width; this crate takes the
    /// fraction of the width.
    fn overlap(&self, width: Option<Real>) -> Result<Option<Real>, ConfigError> {
        let width = width.unwrap_or(
            MachineSettings::DEFAULT_NOZZLE * MachineSettings::DEFAULT_LINE_WIDTH_PER_NOZZLE,
        );
        Ok(
            match self.value("infill_overlap", "mm, or a percentage of the width")? {
                Some(Value::Number(mm)) => Some(mm / width),
                Some(Value::Percent(p)) => Some(p / 100.0),
                None => None,
            },
        )
    }
}

/// A config value read as a number: plain, or a percentage.
#[derive(Debug, Clone, Copy)]
enum Value {
    Number(Real),
    Percent(Real),
}

/// A PrusaSlicer script as a template of this crate's placeholders (see the module docs),
/// or why it cannot be one.
fn script(
    text: &str,
    values: &BTreeMap<String, (usize, String)>,
    used: &mut Vec<String>,
) -> Result<GcodeTemplate, String> {
    // Exported configs write a script on one line, its newlines as `\n`.
    let text = text.replace("\\n", "\n").replace("\\\"", "\"");
    let mut ours = |key: &str| -> Option<String> {
        let (base, _) = split_index(key);
        if values.contains_key(base) && !used.iter().any(|u| u == base) {
            used.push(base.to_string());
        }
        if let Some((_, name)) = PLACEHOLDER_NAMES.iter().find(|(p, _)| *p == base) {
            return Some(format!("{{{name}}}"));
        }
        let (_, v) = values.get(base)?;
        let first = v.split(',').next().unwrap_or("").trim();
        Some(first.replace('{', "{{").replace('}', "}}"))
    };
    let mut out = String::with_capacity(text.len());
    let mut rest = text.as_str();
    let mut line = 1;
    while let Some(c) = rest.chars().next() {
        match c {
            '{' => {
                let Some(end) = rest.find('}') else {
                    return Err(format!("an unmatched {{ on line {line}"));
                };
                let inner = rest[1..end].trim();
                match ours(inner).filter(|_| is_key(inner)) {
                    Some(v) => out.push_str(&v),
                    None => {
                        return Err(format!(
                            "{{{inner}}} on line {line} (PrusaSlicer's macro language is not run here)"
                        ));
                    }
                }
                rest = &rest[end + 1..];
            }
            '[' => {
                let end = rest.find(']');
                let inner = end.map(|e| &rest[1..e]);
                match inner.filter(|k| is_key(k)).and_then(|k| ours(&legacy(k))) {
                    Some(v) => {
                        out.push_str(&v);
                        rest = &rest[end.map_or(1, |e| e + 1)..];
                    }
                    None => {
                        out.push('[');
                        rest = &rest[1..];
                    }
                }
            }
            '}' => {
                out.push_str("}}");
                rest = &rest[1..];
            }
            _ => {
                if c == '\n' {
                    line += 1;
                }
                out.push(c);
                rest = &rest[c.len_utf8()..];
            }
        }
    }
    GcodeTemplate::parse(&out).map_err(|e| e.to_string())
}

/// Whether `s` is a key, optionally indexed: `temperature`, `temperature[0]`.
fn is_key(s: &str) -> bool {
    let (base, index) = split_index(s);
    !base.is_empty()
        && base.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
        && index.is_none_or(|i| {
            !i.is_empty() && i.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
        })
}

/// `key[i]` → (`key`, `Some(i)`); `key` → (`key`, `None`).
fn split_index(s: &str) -> (&str, Option<&str>) {
    match s.split_once('[') {
        Some((base, rest)) => (base, rest.strip_suffix(']')),
        None => (s, None),
    }
}

/// The legacy `[key_0]` of a list's first value: `key`.
fn legacy(key: &str) -> String {
    match key.rsplit_once('_') {
        Some((base, i)) if !i.is_empty() && i.chars().all(|c| c.is_ascii_digit()) => {
            base.to_string()
        }
        _ => key.to_string(),
    }
}

#[cfg(test)]
#[path = "config_tests.rs"]
mod config_tests;
