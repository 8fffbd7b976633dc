//! The names of a study's figures: what each file stem under `plots/` shows. [`plots`]
//! names the figures it draws with [`Figure::stem`]; `report.md` reads the stems back with
//! [`Figure::parse`] to group and caption them ([`sections`]), so the two cannot drift apart.
//!
//! [`plots`]: super::plots

use crate::report::page::{FigureLink, FigureSection};

/// A quantity drawn against time at a monitor point: the `timeseries.csv` column suffix,
/// the file-name part, the title and the axis label.
#[derive(Debug, PartialEq)]
pub struct MonitorQuantity {
    pub suffix: &'static str,
    pub file: &'static str,
    pub title: &'static str,
    pub axis: &'static str,
}

pub const MONITOR_QUANTITIES: [MonitorQuantity; 5] = [
    MonitorQuantity {
        suffix: "_pw_mpa",
        file: "pw",
        title: "Water pressure",
        axis: "pw (MPa)",
    },
    MonitorQuantity {
        suffix: "_pg_mpa",
        file: "pg",
        title: "Gas pressure",
        axis: "pg (MPa)",
    },
    MonitorQuantity {
        suffix: "_sw",
        file: "sw",
        title: "Water saturation",
        axis: "S_w (-)",
    },
    MonitorQuantity {
        suffix: "_uy_mm",
        file: "uy",
        title: "Vertical displacement",
        axis: "u_y (mm)",
    },
    MonitorQuantity {
        suffix: "_sv_mpa",
        file: "sv",
        title: "Total vertical stress (compression positive)",
        axis: "σ_v (MPa)",
    },
];

/// A nodal field drawn as a map: the file-name part, the name and the colour bar's label.
#[derive(Debug, PartialEq)]
pub struct FieldQuantity {
    pub file: &'static str,
    pub name: &'static str,
    pub bar: &'static str,
    /// What the caption adds after the time (empty for none).
    pub note: &'static str,
}

/// The fields of a map figure, in the order the report shows them: the phase field first.
pub const FIELD_QUANTITIES: [FieldQuantity; 4] = [
    FieldQuantity {
        file: "phase_field",
        name: "phase field",
        bar: "phase field d (-)",
        note: "",
    },
    FieldQuantity {
        file: "pw",
        name: "water pressure",
        bar: "water pressure pw (MPa)",
        note: "",
    },
    FieldQuantity {
        file: "pg",
        name: "gas pressure",
        bar: "gas pressure pg (MPa)",
        note: ", with the gas flux as arrows (length ∝ log |q| over three decades)",
    },
    FieldQuantity {
        file: "sw",
        name: "water saturation",
        bar: "water saturation S_w (-)",
        note: "",
    },
];

/// A quantity of `profiles.csv` drawn along a cut line: its column, its name and the axis label.
#[derive(Debug, PartialEq)]
pub struct ProfileQuantity {
    pub column: &'static str,
    pub name: &'static str,
    pub axis: &'static str,
}

impl ProfileQuantity {
    /// The file-name part: the column without its unit.
    pub fn file(&self) -> &'static str {
        self.column.trim_end_matches("_mpa")
    }
}

pub const PROFILE_QUANTITIES: [ProfileQuantity; 5] = [
    ProfileQuantity {
        column: "pw_mpa",
        name: "Water pressure",
        axis: "pw (MPa)",
    },
    ProfileQuantity {
        column: "d",
        name: "Phase field",
        axis: "d (-)",
    },
    ProfileQuantity {
        column: "ev",
        name: "Volumetric strain",
        axis: "ε_v (-)",
    },
    ProfileQuantity {
        column: "pg_mpa",
        name: "Gas pressure",
        axis: "pg (MPa)",
    },
    ProfileQuantity {
        column: "sw",
        name: "Water saturation",
        axis: "S_w (-)",
    },
];

/// When a field map shows its fields: at a `fields_at` time (its label as in the snapshot's
/// file name, `10000s`, `0p5s`) or at the end.
#[derive(Clone, Debug, PartialEq)]
pub enum At {
    Time(String),
    End,
}

impl At {
    const END: &'static str = "end";

    fn parse(label: &str) -> Option<At> {
        match label {
            Self::END => Some(At::End),
            _ => At::seconds_of(label).map(|_| At::Time(label.to_string())),
        }
    }

    fn label(&self) -> &str {
        match self {
            At::Time(l) => l,
            At::End => Self::END,
        }
    }

    /// The time of a snapshot label (`0p5s` → 0.5), if it is one.
    pub fn seconds_of(label: &str) -> Option<f64> {
        label.strip_suffix('s')?.replace('p', ".").parse().ok()
    }

    /// The order of the report's sections: the times in order, then the end.
    fn order(&self) -> f64 {
        match self {
            At::Time(l) => At::seconds_of(l).unwrap_or(f64::NAN),
            At::End => f64::INFINITY,
        }
    }

    fn describe(&self) -> String {
        match self {
            At::Time(l) => format!("at t = {} s", At::seconds_of(l).map_or(l.clone(), |t| t.to_string())),
            At::End => "at the end".into(),
        }
    }
}

/// One figure of a study, as `plots/<stem>.png` and `.svg`.
#[derive(Clone, Debug, PartialEq)]
pub enum Figure {
    /// The injection zone's (water) pressure of every case against time.
    Pressure,
    /// The injection zone's gas pressure of every case (two-phase runs).
    GasPressure,
    Monitor {
        name: String,
        quantity: &'static MonitorQuantity,
    },
    /// A nodal field of every case side by side.
    Field { quantity: &'static FieldQuantity, at: At },
    /// A quantity along a cut line, a curve per case and time.
    Profile {
        cut: String,
        quantity: &'static ProfileQuantity,
    },
}

impl Figure {
    /// The file stem under `plots/`.
    pub fn stem(&self) -> String {
        match self {
            Figure::Pressure => "pressure".into(),
            Figure::GasPressure => "gas_pressure".into(),
            Figure::Monitor { name, quantity } => format!("monitor_{name}_{}", quantity.file),
            Figure::Field { quantity, at } => format!("{}_{}", quantity.file, at.label()),
            Figure::Profile { cut, quantity } => format!("profile_{cut}_{}", quantity.file()),
        }
    }

    /// The figure a stem names, if it is one of [`Figure::stem`]'s.
    pub fn parse(stem: &str) -> Option<Figure> {
        match stem {
            "pressure" => return Some(Figure::Pressure),
            "gas_pressure" => return Some(Figure::GasPressure),
            _ => {}
        }
        if let Some(rest) = stem.strip_prefix("monitor_") {
            return MONITOR_QUANTITIES.iter().find_map(|q| {
                let name = rest.strip_suffix(q.file)?.strip_suffix('_')?;
                (!name.is_empty()).then(|| Figure::Monitor {
                    name: name.to_string(),
                    quantity: q,
                })
            });
        }
        if let Some(rest) = stem.strip_prefix("profile_") {
            return PROFILE_QUANTITIES.iter().find_map(|q| {
                let cut = rest.strip_suffix(q.file())?.strip_suffix('_')?;
                (!cut.is_empty()).then(|| Figure::Profile {
                    cut: cut.to_string(),
                    quantity: q,
                })
            });
        }
        FIELD_QUANTITIES.iter().find_map(|q| {
            let at = At::parse(stem.strip_prefix(q.file)?.strip_prefix('_')?)?;
            Some(Figure::Field { quantity: q, at })
        })
    }

    /// A caption for the report.
    pub fn caption(&self) -> String {
        match self {
            Figure::Pressure => "Injection-zone pressure against time".into(),
            Figure::GasPressure => "Injection-zone gas pressure against time".into(),
            Figure::Monitor { name, quantity } => format!("{} at {name}", quantity.title),
            Figure::Field { quantity, at } => {
                format!("{} {}{}", capitalised(quantity.name), at.describe(), quantity.note)
            }
            Figure::Profile { cut, quantity } => format!("{} along {cut}", quantity.name),
        }
    }

    /// The report section the figure belongs to, with its place in the page.
    fn section(&self) -> (SectionKey, String) {
        match self {
            Figure::Pressure | Figure::GasPressure => (SectionKey::Pressure, "Injection pressure".into()),
            Figure::Monitor { name, .. } => (SectionKey::Monitor(name.clone()), format!("Monitor {name}")),
            Figure::Field { at, .. } => (SectionKey::Field(at.order()), format!("Fields {}", at.describe())),
            Figure::Profile { cut, .. } => (SectionKey::Profile(cut.clone()), format!("Profiles along {cut}")),
        }
    }

    /// The figure's place within its section.
    fn rank(&self) -> usize {
        match self {
            Figure::Pressure => 0,
            Figure::GasPressure => 1,
            Figure::Monitor { quantity, .. } => MONITOR_QUANTITIES.iter().position(|q| q == *quantity).unwrap_or(0),
            Figure::Field { quantity, .. } => FIELD_QUANTITIES.iter().position(|q| q == *quantity).unwrap_or(0),
            Figure::Profile { quantity, .. } => PROFILE_QUANTITIES.iter().position(|q| q == *quantity).unwrap_or(0),
        }
    }
}

fn capitalised(s: &str) -> String {
    let mut c = s.chars();
    c.next()
        .map_or(String::new(), |f| f.to_uppercase().collect::<String>() + c.as_str())
}

/// The report's sections in page order: the pressures, the monitors, the fields by time,
/// the profiles, then any other figure.
#[derive(Clone, Debug, PartialEq, PartialOrd)]
enum SectionKey {
    Pressure,
    Monitor(String),
    Field(f64),
    Profile(String),
    Other,
}

/// The figures `plots/<stem>.png` (with `<stem>.svg` where `has_svg` says so) grouped into
/// the report's sections, each sorted; a stem that names no [`Figure`] goes under "Other
/// figures".
pub fn sections(stems: &[String], has_svg: impl Fn(&str) -> bool) -> Vec<FigureSection> {
    let mut keyed: Vec<(SectionKey, String, usize, FigureLink)> = stems
        .iter()
        .map(|stem| {
            let figure = Figure::parse(stem);
            let (key, heading) = figure
                .as_ref()
                .map_or((SectionKey::Other, "Other figures".into()), Figure::section);
            let link = FigureLink {
                caption: figure.as_ref().map_or(stem.clone(), Figure::caption),
                png: format!("plots/{stem}.png"),
                svg: has_svg(stem).then(|| format!("plots/{stem}.svg")),
            };
            (key, heading, figure.as_ref().map_or(0, Figure::rank), link)
        })
        .collect();
    keyed.sort_by(|a, b| {
        a.0.partial_cmp(&b.0)
            .unwrap_or(std::cmp::Ordering::Equal)
            .then(a.2.cmp(&b.2))
            .then_with(|| a.3.png.cmp(&b.3.png))
    });
    let mut out: Vec<FigureSection> = Vec::new();
    let mut last: Option<SectionKey> = None;
    for (key, heading, _, link) in keyed {
        if last.as_ref() != Some(&key) {
            out.push(FigureSection {
                heading,
                figures: Vec::new(),
            });
            last = Some(key);
        }
        out.last_mut().expect("a section was pushed").figures.push(link);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_stem_parses_back_to_its_figure() {
        let mut figures = vec![Figure::Pressure, Figure::GasPressure];
        for quantity in &MONITOR_QUANTITIES {
            figures.push(Figure::Monitor {
                name: "top_A".into(),
                quantity,
            });
        }
        for quantity in &FIELD_QUANTITIES {
            for at in [At::Time("10000s".into()), At::Time("0p5s".into()), At::End] {
                figures.push(Figure::Field { quantity, at });
            }
        }
        for quantity in &PROFILE_QUANTITIES {
            figures.push(Figure::Profile {
                cut: "A_B".into(),
                quantity,
            });
        }
        for f in figures {
            assert_eq!(Figure::parse(&f.stem()), Some(f.clone()), "{}", f.stem());
        }
        for stem in ["monitor__pw", "profile_pw", "pw_later", "bench"] {
            assert_eq!(Figure::parse(stem), None, "{stem}");
        }
    }

    #[test]
    fn sections_follow_the_page_order() {
        let stems: Vec<String> = [
            "profile_AB_ev",
            "pw_end",
            "phase_field_end",
            "pw_10000s",
            "pw_500s",
            "monitor_A_sw",
            "monitor_A_pw",
            "gas_pressure",
            "pressure",
            "sketch",
        ]
        .map(String::from)
        .into();
        let s = sections(&stems, |stem| stem != "sketch");
        let headings: Vec<&str> = s.iter().map(|s| s.heading.as_str()).collect();
        assert_eq!(
            headings,
            [
                "Injection pressure",
                "Monitor A",
                "Fields at t = 500 s",
                "Fields at t = 10000 s",
                "Fields at the end",
                "Profiles along AB",
                "Other figures"
            ]
        );
        let pngs = |i: usize| -> Vec<&str> { s[i].figures.iter().map(|f| f.png.as_str()).collect() };
        assert_eq!(pngs(0), ["plots/pressure.png", "plots/gas_pressure.png"]);
        assert_eq!(pngs(1), ["plots/monitor_A_pw.png", "plots/monitor_A_sw.png"]);
        assert_eq!(pngs(4), ["plots/phase_field_end.png", "plots/pw_end.png"]);
        assert_eq!(s[4].figures[1].caption, "Water pressure at the end");
        assert_eq!(s[4].figures[1].svg.as_deref(), Some("plots/pw_end.svg"));
        assert_eq!(s[6].figures[0].svg, None);
    }
}
