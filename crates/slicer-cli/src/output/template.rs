//! G-code templates: a start or end script with `{placeholder}`s, as slicer users write
//! them (`M104 S{temperature}`). `{{` and `}}` stand for literal braces. An unknown
//! placeholder is an error when the template is read, not when it is written.

use std::fmt;

/// The placeholders a template may use, and what they stand for.
pub const PLACEHOLDERS: [(&str, &str); 15] = [
    ("temperature", "nozzle temperature, °C"),
    ("bed_temperature", "bed temperature, °C"),
    ("first_layer_height", "height of the first layer, mm"),
    (
        "first_layer_speed",
        "printing speed of the first layer, mm/s",
    ),
    ("nozzle_diameter", "nozzle diameter, mm"),
    ("filament_diameter", "filament diameter, mm"),
    ("line_width", "extrusion width, mm"),
    ("layer_count", "number of layers"),
    ("max_z", "height of the part's top, mm"),
    ("bed_x", "bed size along x, mm"),
    ("bed_y", "bed size along y, mm"),
    ("print_speed", "printing speed, mm/s"),
    ("travel_speed", "travel speed, mm/s"),
    ("retract", "retraction length, mm"),
    ("filament_used", "filament the part takes, mm"),
];

/// Why a template was refused.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum TemplateError {
    /// `{name}` is not one of [`PLACEHOLDERS`].
    ///
    /// How to fix: use a known placeholder, or write `{{`/`}}` for literal braces.
    #[error("unknown placeholder {{{name}}} on line {line}; known: {}", known())]
    UnknownPlaceholder {
        /// The name between the braces.
        name: String,
        /// 1-based line.
        line: usize,
    },
    /// A `{` without its `}` (or a lone `}`).
    #[error("unmatched brace on line {line}; write {{{{ or }}}} for a literal brace")]
    UnmatchedBrace {
        /// 1-based line.
        line: usize,
    },
}

fn known() -> String {
    PLACEHOLDERS
        .iter()
        .map(|(n, _)| format!("{{{n}}}"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// One piece of a template.
#[derive(Debug, Clone, PartialEq, Eq)]
enum Part {
    Text(String),
    Placeholder(&'static str),
}

/// A checked template.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct GcodeTemplate {
    parts: Vec<Part>,
}

impl GcodeTemplate {
    /// Reads a template, checking every placeholder.
    ///
    /// # Errors
    /// [`TemplateError`] naming the first bad placeholder or brace and its line.
    pub fn parse(text: &str) -> Result<Self, TemplateError> {
        let mut parts = Vec::new();
        let mut literal = String::new();
        let mut line = 1;
        let mut chars = text.chars().peekable();
        while let Some(c) = chars.next() {
            match c {
                '{' if chars.peek() == Some(&'{') => {
                    chars.next();
                    literal.push('{');
                }
                '}' if chars.peek() == Some(&'}') => {
                    chars.next();
                    literal.push('}');
                }
                '{' => {
                    let mut name = String::new();
                    loop {
                        match chars.next() {
                            Some('}') => break,
                            Some('\n') | Some('{') | None => {
                                return Err(TemplateError::UnmatchedBrace { line });
                            }
                            Some(c) => name.push(c),
                        }
                    }
                    let trimmed = name.trim();
                    let Some((known, _)) = PLACEHOLDERS.iter().find(|(n, _)| *n == trimmed) else {
                        return Err(TemplateError::UnknownPlaceholder {
                            name: trimmed.to_owned(),
                            line,
                        });
                    };
                    if !literal.is_empty() {
                        parts.push(Part::Text(std::mem::take(&mut literal)));
                    }
                    parts.push(Part::Placeholder(known));
                }
                '}' => return Err(TemplateError::UnmatchedBrace { line }),
                c => {
                    if c == '\n' {
                        line += 1;
                    }
                    literal.push(c);
                }
            }
        }
        if !literal.is_empty() {
            parts.push(Part::Text(literal));
        }
        Ok(Self { parts })
    }

    /// The template with every placeholder replaced by `value(name)`.
    #[must_use]
    pub fn render(&self, value: &dyn Fn(&str) -> String) -> String {
        let mut out = String::new();
        for part in &self.parts {
            match part {
                Part::Text(t) => out.push_str(t),
                Part::Placeholder(name) => out.push_str(&value(name)),
            }
        }
        out
    }
}

impl fmt::Display for GcodeTemplate {
    /// The template as text again (braces escaped).
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for part in &self.parts {
            match part {
                Part::Text(t) => f.write_str(&t.replace('{', "{{").replace('}', "}}"))?,
                Part::Placeholder(n) => write!(f, "{{{n}}}")?,
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn placeholders_are_checked_and_replaced() {
        let t = GcodeTemplate::parse("M104 S{temperature}\nM140 S{ bed_temperature } ; {{x}}\n")
            .unwrap();
        let out = t.render(&|n| match n {
            "temperature" => "215".into(),
            _ => "60".into(),
        });
        assert_eq!(out, "M104 S215\nM140 S60 ; {x}\n");
        assert_eq!(GcodeTemplate::parse(&t.to_string()).unwrap(), t);
        let e = GcodeTemplate::parse("G28\nM104 S{temprature}\n").unwrap_err();
        assert_eq!(
            e,
            TemplateError::UnknownPlaceholder {
                name: "temprature".into(),
                line: 2
            }
        );
        assert!(e.to_string().contains("{temperature}"));
        assert_eq!(
            GcodeTemplate::parse("M104 S{temperature\n").unwrap_err(),
            TemplateError::UnmatchedBrace { line: 1 }
        );
        assert!(GcodeTemplate::parse("}").is_err());
    }
}
