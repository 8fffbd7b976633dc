//! Quantities with units, as study files write them (`"5.8 MPa"`, `"0.3 kg/(m^3 s)"`,
//! `infinite`), converted to SI (m, s, Pa, kg, K, mol).
//!
//! A unit expression is parsed, not looked up: each symbol is an optionally prefixed base
//! unit with an integer exponent, and the expression's dimension exponents are checked
//! against the dimension the key expects. A bare number means SI.

use serde::{Deserialize, Serialize};
use std::fmt;

/// Physical dimension expected at a key.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Dimension {
    Dimensionless,
    Length,
    Time,
    /// Also stress and elastic modulus.
    Pressure,
    /// m^2
    Permeability,
    /// Pa s
    Viscosity,
    /// Pa/m
    StiffnessPerLength,
    /// kg/(m^3 s)
    MassSourceRate,
    /// kg/(m^2 s)
    MassFlux,
    /// kg/m^3
    Density,
    /// J/m^2 = N/m = Pa m
    FractureEnergy,
    /// K (absolute only)
    Temperature,
    /// kg/mol
    MolarMass,
}

/// Exponents of (m, kg, s, K, mol).
type Dims = [i32; 5];

const M: usize = 0;
const KG: usize = 1;
const S: usize = 2;
const K: usize = 3;
const MOL: usize = 4;

const PA_DIMS: Dims = [-1, 1, -2, 0, 0];

impl Dimension {
    const ALL: [Dimension; 13] = [
        Dimension::Dimensionless,
        Dimension::Length,
        Dimension::Time,
        Dimension::Pressure,
        Dimension::Permeability,
        Dimension::Viscosity,
        Dimension::StiffnessPerLength,
        Dimension::MassSourceRate,
        Dimension::MassFlux,
        Dimension::Density,
        Dimension::FractureEnergy,
        Dimension::Temperature,
        Dimension::MolarMass,
    ];

    /// The SI unit values of this dimension are expressed in (`"1"` when dimensionless).
    pub fn si_unit(self) -> &'static str {
        match self {
            Dimension::Dimensionless => "1",
            Dimension::Length => "m",
            Dimension::Time => "s",
            Dimension::Pressure => "Pa",
            Dimension::Permeability => "m^2",
            Dimension::Viscosity => "Pa s",
            Dimension::StiffnessPerLength => "Pa/m",
            Dimension::MassSourceRate => "kg/(m^3 s)",
            Dimension::MassFlux => "kg/(m^2 s)",
            Dimension::Density => "kg/m^3",
            Dimension::FractureEnergy => "J/m^2",
            Dimension::Temperature => "K",
            Dimension::MolarMass => "kg/mol",
        }
    }

    fn exponents(self) -> Dims {
        match self {
            Dimension::Dimensionless => [0, 0, 0, 0, 0],
            Dimension::Length => [1, 0, 0, 0, 0],
            Dimension::Time => [0, 0, 1, 0, 0],
            Dimension::Pressure => PA_DIMS,
            Dimension::Permeability => [2, 0, 0, 0, 0],
            Dimension::Viscosity => [-1, 1, -1, 0, 0],
            Dimension::StiffnessPerLength => [-2, 1, -2, 0, 0],
            Dimension::MassSourceRate => [-3, 1, -1, 0, 0],
            Dimension::MassFlux => [-2, 1, -1, 0, 0],
            Dimension::Density => [-3, 1, 0, 0, 0],
            Dimension::FractureEnergy => [0, 1, -2, 0, 0],
            Dimension::Temperature => [0, 0, 0, 1, 0],
            Dimension::MolarMass => [0, 1, 0, 0, -1],
        }
    }

    fn name(self) -> &'static str {
        match self {
            Dimension::Dimensionless => "dimensionless number",
            Dimension::Length => "length",
            Dimension::Time => "time",
            Dimension::Pressure => "pressure",
            Dimension::Permeability => "permeability",
            Dimension::Viscosity => "viscosity",
            Dimension::StiffnessPerLength => "stiffness per length",
            Dimension::MassSourceRate => "mass source rate",
            Dimension::MassFlux => "mass flux",
            Dimension::Density => "density",
            Dimension::FractureEnergy => "fracture energy",
            Dimension::Temperature => "temperature",
            Dimension::MolarMass => "molar mass",
        }
    }

    /// What a user should write instead, for error messages.
    fn hint(self) -> &'static str {
        match self {
            Dimension::Dimensionless => "expected a bare number or a percentage like 30 %",
            Dimension::Length => "expected a unit like m, mm, um, km",
            Dimension::Time => "expected a unit like s, min, h, d",
            Dimension::Pressure => "expected a unit like Pa, kPa, MPa, GPa",
            Dimension::Permeability => "expected a unit like m^2",
            Dimension::Viscosity => "expected a unit like Pa s, mPa s",
            Dimension::StiffnessPerLength => "expected a unit like Pa/m, MPa/m, GPa/m",
            Dimension::MassSourceRate => "expected a unit like kg/(m^3 s)",
            Dimension::MassFlux => "expected a unit like kg/(m^2 s)",
            Dimension::Density => "expected a unit like kg/m^3, g/cm^3",
            Dimension::FractureEnergy => "expected a unit like J/m^2, N/m, Pa m",
            Dimension::Temperature => "expected a unit like K",
            Dimension::MolarMass => "expected a unit like kg/mol, g/mol",
        }
    }
}

/// What a study file wrote at a quantity key, before conversion: a YAML number or string.
#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
#[serde(untagged)]
pub enum RawQuantity {
    Number(f64),
    Text(String),
}

/// A converted value.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Value {
    Finite(f64),
    Infinite,
}

/// A quantity that could not be read as the expected dimension.
#[derive(Clone, Debug, PartialEq)]
pub struct UnitError {
    /// What the study file wrote.
    pub text: String,
    pub expected: Dimension,
    pub reason: String,
}

impl fmt::Display for UnitError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "\"{}\" is not a {} ({}): {}",
            self.text,
            self.expected.name(),
            self.expected.hint(),
            self.reason
        )
    }
}

impl std::error::Error for UnitError {}

impl RawQuantity {
    /// Converts to SI; a bare number is already SI, YAML `.inf` is infinite.
    pub fn to_si(&self, dim: Dimension) -> Result<Value, UnitError> {
        match self {
            RawQuantity::Text(text) => parse_quantity(text, dim),
            RawQuantity::Number(x) if x.is_nan() => Err(self.error(dim, "NaN is not a quantity")),
            RawQuantity::Number(x) if *x == f64::INFINITY => Ok(Value::Infinite),
            RawQuantity::Number(x) if x.is_infinite() => Err(self.error(dim, "negative infinity is not a quantity")),
            RawQuantity::Number(x) => Ok(Value::Finite(*x)),
        }
    }

    /// Like [`RawQuantity::to_si`], for keys where infinity makes no sense.
    pub fn finite_si(&self, dim: Dimension) -> Result<f64, UnitError> {
        match self.to_si(dim)? {
            Value::Finite(x) => Ok(x),
            Value::Infinite => Err(self.error(dim, "infinite is not allowed here; give a finite value")),
        }
    }

    fn error(&self, dim: Dimension, reason: &str) -> UnitError {
        let text = match self {
            RawQuantity::Number(x) => x.to_string(),
            RawQuantity::Text(t) => t.clone(),
        };
        UnitError {
            text,
            expected: dim,
            reason: reason.to_string(),
        }
    }
}

/// Parses `"<number> [unit]"` or `infinite`/`inf` (optionally followed by a unit, which is
/// then checked too) into SI. Without a unit the number is taken as SI.
pub fn parse_quantity(text: &str, dim: Dimension) -> Result<Value, UnitError> {
    let error = |reason: String| UnitError {
        text: text.to_string(),
        expected: dim,
        reason,
    };
    let trimmed = text.trim();
    if trimmed.is_empty() {
        return Err(error("empty; expected a number and a unit, e.g. \"5.8 MPa\"".into()));
    }
    let (number, unit) = scan_number(trimmed).map_err(error)?;
    let unit = unit.trim();
    let scale = parse_unit(unit).map_err(error)?;
    if !unit.is_empty() && scale.dims != dim.exponents() {
        let expected = match dim {
            Dimension::Dimensionless => "expected no unit or %".to_string(),
            _ => format!("expected {}", dim.si_unit()),
        };
        return Err(error(format!("found {} in '{unit}', {expected}", describe(scale.dims))));
    }
    match number {
        Number::Infinite => Ok(Value::Infinite),
        Number::Decimal(d) => {
            // Shift the decimal exponent textually so prefixes cost no rounding.
            let exp = d.exp.saturating_add(scale.dec);
            let sign = if d.negative { "-" } else { "" };
            let shifted: f64 = format!("{sign}{}.{}e{exp}", d.int, d.frac)
                .parse()
                .map_err(|_| error("malformed number".into()))?;
            let value = shifted * scale.factor;
            if value.is_finite() {
                Ok(Value::Finite(value))
            } else {
                Err(error("number out of range".into()))
            }
        }
    }
}

enum Number {
    Decimal(Decimal),
    Infinite,
}

/// A number as written: `[-]int.frac e exp`, kept textual until the unit's power of ten is known.
struct Decimal {
    negative: bool,
    int: String,
    frac: String,
    exp: i64,
}

/// Splits the leading number (or infinity word) from the rest.
fn scan_number(text: &str) -> Result<(Number, &str), String> {
    let bytes = text.as_bytes();
    let mut i = 0;
    let negative = bytes.first() == Some(&b'-');
    if matches!(bytes.first(), Some(b'-' | b'+')) {
        i += 1;
    }
    let word_end = text[i..]
        .find(|c: char| !c.is_ascii_alphabetic())
        .map_or(text.len(), |n| i + n);
    let word = text[i..word_end].to_ascii_lowercase();
    if matches!(word.as_str(), "inf" | "infinite" | "infinity") {
        if negative {
            return Err("negative infinity is not a quantity".into());
        }
        return Ok((Number::Infinite, &text[word_end..]));
    }
    if word == "nan" {
        return Err("NaN is not a quantity".into());
    }
    let digits = |from: usize| from + bytes[from..].iter().take_while(|b| b.is_ascii_digit()).count();
    let int_end = digits(i);
    let int = &text[i..int_end];
    let mut frac = "";
    let mut end = int_end;
    if bytes.get(end) == Some(&b'.') {
        let frac_end = digits(end + 1);
        frac = &text[end + 1..frac_end];
        end = frac_end;
    }
    if int.is_empty() && frac.is_empty() {
        return Err("no number; expected a number and a unit, e.g. \"5.8 MPa\", or \"infinite\"".into());
    }
    let mut exp: i64 = 0;
    if matches!(bytes.get(end), Some(b'e' | b'E')) {
        let mut j = end + 1;
        let exp_negative = bytes.get(j) == Some(&b'-');
        if matches!(bytes.get(j), Some(b'-' | b'+')) {
            j += 1;
        }
        let exp_end = digits(j);
        // `5 e` or `5em` is not an exponent; leave it to the unit parser to reject.
        if exp_end > j {
            let magnitude = text[j..exp_end]
                .bytes()
                .fold(0i64, |acc, b| (acc * 10 + i64::from(b - b'0')).min(1_000_000));
            exp = if exp_negative { -magnitude } else { magnitude };
            end = exp_end;
        }
    }
    let decimal = Decimal {
        negative,
        int: if int.is_empty() { "0" } else { int }.to_string(),
        frac: if frac.is_empty() { "0" } else { frac }.to_string(),
        exp,
    };
    Ok((Number::Decimal(decimal), &text[end..]))
}

/// The SI conversion of a unit expression: `value_si = value * 10^dec * factor`.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Scale {
    dec: i64,
    factor: f64,
    dims: Dims,
}

impl Scale {
    const ONE: Scale = Scale {
        dec: 0,
        factor: 1.0,
        dims: [0; 5],
    };

    const fn base(dec: i64, factor: f64, dims: Dims) -> Scale {
        Scale { dec, factor, dims }
    }

    fn mul(self, other: Scale) -> Scale {
        let mut dims = self.dims;
        for (d, o) in dims.iter_mut().zip(other.dims) {
            *d += o;
        }
        Scale {
            dec: self.dec + other.dec,
            factor: self.factor * other.factor,
            dims,
        }
    }

    fn pow(self, n: i32) -> Scale {
        Scale {
            dec: self.dec * i64::from(n),
            factor: self.factor.powi(n),
            dims: self.dims.map(|d| d * n),
        }
    }
}

/// Units that take SI prefixes.
const BASE_UNITS: [(&str, Scale); 9] = [
    ("m", Scale::base(0, 1.0, [1, 0, 0, 0, 0])),
    ("s", Scale::base(0, 1.0, [0, 0, 1, 0, 0])),
    ("Pa", Scale::base(0, 1.0, PA_DIMS)),
    ("g", Scale::base(-3, 1.0, [0, 1, 0, 0, 0])),
    ("J", Scale::base(0, 1.0, [2, 1, -2, 0, 0])),
    ("N", Scale::base(0, 1.0, [1, 1, -2, 0, 0])),
    ("K", Scale::base(0, 1.0, [0, 0, 0, 1, 0])),
    ("mol", Scale::base(0, 1.0, [0, 0, 0, 0, 1])),
    ("bar", Scale::base(5, 1.0, PA_DIMS)),
];

/// Units recognised only as whole symbols (so `h` is an hour, never a prefix).
const WHOLE_UNITS: [(&str, Scale); 4] = [
    ("min", Scale::base(0, 60.0, [0, 0, 1, 0, 0])),
    ("h", Scale::base(0, 3600.0, [0, 0, 1, 0, 0])),
    ("d", Scale::base(0, 86400.0, [0, 0, 1, 0, 0])),
    ("%", Scale::base(-2, 1.0, [0; 5])),
];

const PREFIXES: [(char, i64); 10] = [
    ('p', -12),
    ('n', -9),
    ('u', -6),
    ('µ', -6), // micro sign
    ('μ', -6), // Greek mu
    ('m', -3),
    ('c', -2),
    ('k', 3),
    ('M', 6),
    ('G', 9),
];

/// Common symbols offered when a symbol is unknown.
const SUGGESTIONS: [&str; 23] = [
    "m", "mm", "cm", "km", "um", "nm", "s", "ms", "min", "h", "d", "Pa", "kPa", "MPa", "GPa", "bar", "g", "kg", "J",
    "N", "kN", "K", "mol",
];

const MAX_EXPONENT: i32 = 12;

/// Resolves one symbol; whole symbols win over prefix readings (`m`, `min`, `mol`).
fn resolve(symbol: &str) -> Option<Scale> {
    let exact = |name: &str| {
        WHOLE_UNITS
            .iter()
            .chain(BASE_UNITS.iter())
            .find(|(n, _)| *n == name)
            .map(|(_, s)| *s)
    };
    if let Some(scale) = exact(symbol) {
        return Some(scale);
    }
    let first = symbol.chars().next()?;
    let (_, dec) = PREFIXES.iter().find(|(p, _)| *p == first)?;
    let rest = &symbol[first.len_utf8()..];
    let (_, base) = BASE_UNITS.iter().find(|(n, _)| *n == rest)?;
    Some(base.mul(Scale::base(*dec, 1.0, [0; 5])))
}

fn unknown_symbol(symbol: &str) -> String {
    // A missing space (`Pas`) is likelier than a typo when the symbol splits into known units.
    let splits: Vec<String> = symbol
        .char_indices()
        .skip(1)
        .filter(|(i, _)| resolve(&symbol[..*i]).is_some() && resolve(&symbol[*i..]).is_some())
        .map(|(i, _)| format!("{} {}", &symbol[..i], &symbol[i..]))
        .collect();
    let candidates = if splits.is_empty() {
        nearest_known(symbol)
    } else {
        splits
    };
    let quoted: Vec<String> = candidates.iter().map(|c| format!("'{c}'")).collect();
    match quoted.len() {
        0 => format!("unknown unit '{symbol}'"),
        _ => format!("unknown unit '{symbol}' (did you mean {}?)", quoted.join(" or ")),
    }
}

/// Known symbols nearest by edit distance, ignoring case first, then with case.
///
/// Not [`crate::suggest::nearest`]: symbols are short and often differ only in case
/// (`gpa` → `GPa`), so every symbol at the best distance is listed and at most 2 edits
/// (fewer than the symbol's length) are accepted.
fn nearest_known(symbol: &str) -> Vec<String> {
    let len = symbol.chars().count();
    let lower = symbol.to_lowercase();
    let scored = SUGGESTIONS.iter().map(|c| {
        let key = (
            strsim::levenshtein(&lower, &c.to_lowercase()),
            strsim::levenshtein(symbol, c),
        );
        (key, *c)
    });
    let plausible: Vec<_> = scored.filter(|((ci, _), _)| *ci <= 2 && *ci < len).collect();
    let Some(best) = plausible.iter().map(|(k, _)| *k).min() else {
        return Vec::new();
    };
    plausible
        .into_iter()
        .filter(|(k, _)| *k == best)
        .map(|(_, c)| c.to_string())
        .collect()
}

#[derive(Clone, Debug, PartialEq)]
enum Tok {
    Sym(String),
    Pow(i32),
    Mul,
    Div,
    Open,
    Close,
}

fn is_symbol_char(c: char) -> bool {
    c.is_ascii_alphabetic() || c == 'µ' || c == 'μ'
}

fn superscript_digit(c: char) -> Option<i64> {
    match c {
        '⁰' => Some(0),
        '¹' => Some(1),
        '²' => Some(2),
        '³' => Some(3),
        '⁴'..='⁹' => Some(i64::from(c as u32 - '⁴' as u32) + 4),
        _ => None,
    }
}

fn exponent(negative: bool, magnitude: i64) -> Result<i32, String> {
    if magnitude > i64::from(MAX_EXPONENT) {
        return Err(format!("exponent {magnitude} is too large"));
    }
    let n = magnitude as i32;
    Ok(if negative { -n } else { n })
}

fn tokenize(unit: &str) -> Result<Vec<Tok>, String> {
    let chars: Vec<char> = unit.chars().collect();
    let digits_from = |mut i: usize| {
        while chars.get(i).is_some_and(|c| c.is_ascii_digit()) {
            i += 1;
        }
        i
    };
    let mut toks = Vec::new();
    let mut i = 0;
    while let Some(&c) = chars.get(i) {
        match c {
            _ if c.is_whitespace() => i += 1,
            '*' | '·' | '⋅' => {
                toks.push(Tok::Mul);
                i += 1;
            }
            '/' => {
                toks.push(Tok::Div);
                i += 1;
            }
            '(' => {
                toks.push(Tok::Open);
                i += 1;
            }
            ')' => {
                toks.push(Tok::Close);
                i += 1;
            }
            '^' => {
                i += 1;
                while chars.get(i).is_some_and(|c| c.is_whitespace()) {
                    i += 1;
                }
                let negative = chars.get(i) == Some(&'-');
                if matches!(chars.get(i), Some('-' | '+')) {
                    i += 1;
                }
                let end = digits_from(i);
                if end == i {
                    return Err("expected an integer exponent after '^'".into());
                }
                if chars.get(end) == Some(&'.') {
                    return Err("exponents must be integers".into());
                }
                let magnitude = chars[i..end]
                    .iter()
                    .fold(0i64, |acc, d| (acc * 10 + i64::from(*d as u8 - b'0')).min(1000));
                toks.push(Tok::Pow(exponent(negative, magnitude)?));
                i = end;
            }
            '⁻' | '⁺' => {
                i += 1;
                let start = i;
                let mut magnitude = 0i64;
                while let Some(d) = chars.get(i).copied().and_then(superscript_digit) {
                    magnitude = (magnitude * 10 + d).min(1000);
                    i += 1;
                }
                if i == start {
                    return Err(format!("expected superscript digits after '{c}'"));
                }
                toks.push(Tok::Pow(exponent(c == '⁻', magnitude)?));
            }
            _ if superscript_digit(c).is_some() => {
                let mut magnitude = 0i64;
                while let Some(d) = chars.get(i).copied().and_then(superscript_digit) {
                    magnitude = (magnitude * 10 + d).min(1000);
                    i += 1;
                }
                toks.push(Tok::Pow(exponent(false, magnitude)?));
            }
            _ if is_symbol_char(c) => {
                let start = i;
                while chars.get(i).copied().is_some_and(is_symbol_char) {
                    i += 1;
                }
                let symbol: String = chars[start..i].iter().collect();
                if chars.get(i).is_some_and(|c| c.is_ascii_digit()) {
                    let digits: String = chars[i..digits_from(i)].iter().collect();
                    return Err(format!(
                        "write exponents with '^', as in '{symbol}^{digits}', not '{symbol}{digits}'"
                    ));
                }
                toks.push(Tok::Sym(symbol));
            }
            '%' => {
                toks.push(Tok::Sym("%".into()));
                i += 1;
            }
            '°' => return Err("temperatures must be absolute, in K (°C and °F are not supported)".into()),
            _ if c.is_ascii_digit() || c == '.' => {
                let start = i;
                while chars.get(i).is_some_and(|c| c.is_ascii_digit() || *c == '.') {
                    i += 1;
                }
                let number: String = chars[start..i].iter().collect();
                return Err(format!("unexpected number '{number}' in the unit"));
            }
            _ => return Err(format!("unexpected character '{c}'")),
        }
    }
    Ok(toks)
}

const PAREN_HINT: &str = "put a product after '/' in parentheses, as in 'kg/(m^3 s)'";

struct Parser {
    toks: Vec<Tok>,
    pos: usize,
}

impl Parser {
    fn peek(&self) -> Option<&Tok> {
        self.toks.get(self.pos)
    }

    /// `symbol [^n]`; the caller has seen a symbol.
    fn factor(&mut self) -> Result<Scale, String> {
        let Some(Tok::Sym(symbol)) = self.toks.get(self.pos).cloned() else {
            return Err("expected a unit".into());
        };
        self.pos += 1;
        let scale = resolve(&symbol).ok_or_else(|| unknown_symbol(&symbol))?;
        if let Some(Tok::Pow(n)) = self.peek() {
            let n = *n;
            self.pos += 1;
            return Ok(scale.pow(n));
        }
        Ok(scale)
    }

    /// Factors joined by spaces or `*`; stops at anything else. Returns how many factors.
    fn product(&mut self) -> Result<(Scale, usize), String> {
        let mut acc = Scale::ONE;
        let mut count = 0;
        loop {
            match self.peek() {
                Some(Tok::Sym(_)) => {
                    acc = acc.mul(self.factor()?);
                    count += 1;
                }
                Some(Tok::Mul) => {
                    self.pos += 1;
                    if count == 0 || !matches!(self.peek(), Some(Tok::Sym(_))) {
                        return Err("'*' must stand between two units".into());
                    }
                }
                Some(Tok::Pow(_)) => return Err("an exponent must follow a unit symbol".into()),
                _ => return Ok((acc, count)),
            }
        }
    }

    /// After `/`: one factor, or one parenthesised product.
    fn denominator(&mut self) -> Result<Scale, String> {
        match self.peek() {
            Some(Tok::Sym(_)) => self.factor(),
            Some(Tok::Open) => {
                self.pos += 1;
                let (scale, count) = self.product()?;
                match self.peek() {
                    Some(Tok::Close) if count > 0 => self.pos += 1,
                    Some(Tok::Close) => return Err("empty parentheses".into()),
                    Some(Tok::Open) => return Err("only one level of parentheses is supported".into()),
                    Some(Tok::Div) => return Err("'/' inside parentheses is not supported".into()),
                    _ => return Err("missing ')'".into()),
                }
                if let Some(Tok::Pow(_)) = self.peek() {
                    return Err("exponents on parentheses are not supported".into());
                }
                Ok(scale)
            }
            _ => Err("expected a unit after '/'".into()),
        }
    }
}

/// Parses `numerator [/ denominator]`; an empty expression is dimensionless.
fn parse_unit(unit: &str) -> Result<Scale, String> {
    let mut p = Parser {
        toks: tokenize(unit)?,
        pos: 0,
    };
    let (numerator, _) = p.product()?;
    match p.peek() {
        None => return Ok(numerator),
        Some(Tok::Div) => p.pos += 1,
        Some(Tok::Open) => return Err(format!("parentheses are only allowed after '/'; {PAREN_HINT}")),
        _ => return Err("unmatched ')'".into()),
    }
    let denominator = p.denominator()?;
    match p.peek() {
        None => Ok(numerator.mul(denominator.pow(-1))),
        Some(Tok::Div) => Err(format!("only one '/' is allowed; {PAREN_HINT}")),
        Some(Tok::Close) => Err("unmatched ')'".into()),
        Some(Tok::Open) => Err("only one level of parentheses is supported".into()),
        _ => Err(format!("ambiguous unit; {PAREN_HINT}")),
    }
}

fn term(symbol: &str, exp: i32) -> Option<String> {
    match exp {
        0 => None,
        1 => Some(symbol.to_string()),
        _ => Some(format!("{symbol}^{exp}")),
    }
}

/// Names a dimension for error messages: its SI unit if it is a known one, else in base
/// units, with a Pa-based form first when that is shorter (`Pa·s^-1 (= kg·m^-1·s^-3)`).
fn describe(dims: Dims) -> String {
    if dims == [0; 5] {
        return "no unit (dimensionless)".into();
    }
    if let Some(dim) = Dimension::ALL.iter().find(|d| d.exponents() == dims) {
        return format!("{} (a {})", dim.si_unit(), dim.name());
    }
    const ORDER: [(usize, &str); 5] = [(KG, "kg"), (M, "m"), (S, "s"), (K, "K"), (MOL, "mol")];
    let base: Vec<String> = ORDER.iter().filter_map(|(i, sym)| term(sym, dims[*i])).collect();
    let base_weight: i32 = dims.iter().map(|e| e.abs()).sum();
    let pascals = dims[KG];
    if pascals != 0 {
        let rest: Dims = std::array::from_fn(|i| dims[i] - pascals * PA_DIMS[i]);
        let pa_weight = pascals.abs() + rest.iter().map(|e| e.abs()).sum::<i32>();
        if pa_weight < base_weight {
            let pa_form: Vec<String> = std::iter::once(term("Pa", pascals))
                .chain(ORDER.iter().map(|(i, sym)| term(sym, rest[*i])))
                .flatten()
                .collect();
            return format!("{} (= {})", pa_form.join("·"), base.join("·"));
        }
    }
    base.join("·")
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::BTreeMap;
    use Dimension::*;

    fn si(text: &str, dim: Dimension) -> f64 {
        match parse_quantity(text, dim) {
            Ok(Value::Finite(x)) => x,
            other => panic!("{text:?} as {dim:?}: {other:?}"),
        }
    }

    fn assert_close(text: &str, dim: Dimension, want: f64) {
        let got = si(text, dim);
        assert!(
            (got - want).abs() <= 1e-12 * want.abs(),
            "{text:?}: got {got:e}, want {want:e}"
        );
    }

    fn err(text: &str, dim: Dimension) -> UnitError {
        match parse_quantity(text, dim) {
            Err(e) => e,
            Ok(v) => panic!("{text:?} as {dim:?} should fail, gave {v:?}"),
        }
    }

    #[test]
    fn study_file_examples() {
        assert_close("5.8 MPa", Pressure, 5.8e6);
        assert_close("0.25 mm", Length, 2.5e-4);
        assert_close("60 GPa/m", StiffnessPerLength, 6e10);
        assert_close("3.4e-21 m^2", Permeability, 3.4e-21);
        assert_close("1e-3 Pa s", Viscosity, 1e-3);
        assert_close("0.3 kg/(m^3 s)", MassSourceRate, 0.3);
        assert_close("1 J/m^2", FractureEnergy, 1.0);
        assert_close("5000 s", Time, 5000.0);
        assert_close("2 h", Time, 7200.0);
        for dim in Dimension::ALL {
            assert_eq!(parse_quantity("infinite", dim), Ok(Value::Infinite));
        }
    }

    #[test]
    fn decimal_prefixes_are_exact() {
        assert_eq!(si("5.8 MPa", Pressure), 5.8e6);
        assert_eq!(si("0.25 mm", Length), 2.5e-4);
        assert_eq!(si("3.4e-21 m^2", Permeability), 3.4e-21);
    }

    #[test]
    fn pressure_prefixes() {
        assert_close("1 Pa", Pressure, 1.0);
        assert_close("1 kPa", Pressure, 1e3);
        assert_close("1 MPa", Pressure, 1e6);
        assert_close("1 GPa", Pressure, 1e9);
        assert_close("2.5 bar", Pressure, 2.5e5);
        assert_close("100 mbar", Pressure, 1e4);
        assert_close("350 kPa", Pressure, 3.5e5);
        assert_close("-5.8 MPa", Pressure, -5.8e6);
        assert_close("+5.8MPa", Pressure, 5.8e6);
    }

    #[test]
    fn ambiguous_symbols() {
        assert_close("3 m", Length, 3.0);
        assert_close("3 mm", Length, 3e-3);
        assert_close("3 Mm", Length, 3e6);
        assert_close("3 min", Time, 180.0);
        assert_close("3 ms", Time, 3e-3);
        assert_close("3 d", Time, 259_200.0);
        assert_close("1 mPa s", Viscosity, 1e-3);
        assert_close("1 ks", Time, 1e3);
        assert!(err("3 ms", Length).reason.contains("found s (a time)"));
        assert!(err("3 min", Length).reason.contains("found s"));
        assert!(err("1 kh", Time).reason.contains("unknown unit 'kh'"));
        assert!(err("1 md", Time).reason.contains("unknown unit 'md'"));
    }

    #[test]
    fn expression_syntax() {
        assert_close("1e-3 Pa*s", Viscosity, 1e-3);
        assert_close("1e-3 Pa·s", Viscosity, 1e-3);
        assert_close("1e-3 Pa  s", Viscosity, 1e-3);
        assert_close("1 N/m", FractureEnergy, 1.0);
        assert_close("1 Pa m", FractureEnergy, 1.0);
        assert_close("1 kJ/m^2", FractureEnergy, 1e3);
        assert_close("1 g/cm^3", Density, 1e3);
        assert_close("2.7 kg / m^3", Density, 2.7);
        assert_close("2 kg/(m^2 s)", MassFlux, 2.0);
        assert_close("2 kg/(m^2*s)", MassFlux, 2.0);
        assert_close("2 kg m^-2 s^-1", MassFlux, 2.0);
        assert_close("3 g/(cm^3 min)", MassSourceRate, 3e3 / 60.0);
        assert_close("1 mm^2", Permeability, 1e-6);
        assert_close("1 m²", Permeability, 1.0);
        assert_close("1 kg m⁻³", Density, 1.0);
        assert_close("5 MPa/mm", StiffnessPerLength, 5e9);
        assert_close("1 um", Length, 1e-6);
        assert_close("1 µm", Length, 1e-6);
        assert_close("1 μm", Length, 1e-6);
        assert_close("7 nm", Length, 7e-9);
        assert_close("3 pm", Length, 3e-12);
        assert_close("4 cm", Length, 4e-2);
        assert_close("18 g/mol", MolarMass, 0.018);
        assert_close("293.15 K", Temperature, 293.15);
        assert_close("1 m^3 m^-1", Permeability, 1.0);
        assert_close("1 kN/m", FractureEnergy, 1e3);
        assert_close(".5 mm", Length, 5e-4);
        assert_close("5. mm", Length, 5e-3);
        assert_close("1E3 Pa", Pressure, 1e3);
    }

    #[test]
    fn bare_numbers_are_si() {
        assert_close("5.8", Pressure, 5.8);
        assert_close("  42  ", Length, 42.0);
        assert_close("0.3", Dimensionless, 0.3);
    }

    #[test]
    fn dimensionless_and_percent() {
        assert_close("30 %", Dimensionless, 0.3);
        assert_close("30%", Dimensionless, 0.3);
        assert_close("1 mm/m", Dimensionless, 1e-3);
        let e = err("5 mm", Dimensionless);
        assert!(e.reason.contains("expected no unit or %"), "{e}");
    }

    #[test]
    fn si_units_parse_to_one() {
        for dim in Dimension::ALL {
            if dim != Dimensionless {
                assert_eq!(si(&format!("1 {}", dim.si_unit()), dim), 1.0, "{dim:?}");
            }
        }
    }

    #[test]
    fn infinity_words() {
        for text in ["inf", "INF", "Infinite", "infinity", "+inf", " inf "] {
            assert_eq!(parse_quantity(text, Length), Ok(Value::Infinite), "{text}");
        }
        assert_eq!(parse_quantity("inf MPa", Pressure), Ok(Value::Infinite));
        assert!(err("inf mm", Pressure).reason.contains("found m"));
        assert!(err("-inf", Pressure).reason.contains("negative infinity"));
        assert!(err("infinitely", Pressure).reason.contains("no number"));
    }

    #[test]
    fn wrong_dimension_names_found_and_expected() {
        let e = err("5.8 MPa", Length);
        assert!(e.reason.contains("found Pa (a pressure)"), "{e}");
        assert!(e.reason.contains("expected m"), "{e}");
        assert_eq!(e.expected, Length);
        assert_eq!(e.text, "5.8 MPa");
        assert!(e
            .to_string()
            .starts_with("\"5.8 MPa\" is not a length (expected a unit like m, mm, um, km): "));
        let e = err("5.8 MPa/s", Pressure);
        assert!(e.reason.contains("found Pa·s^-1 (= kg·m^-1·s^-3)"), "{e}");
        assert!(e.reason.contains("expected Pa"), "{e}");
        let e = err("0.3 kg/m^3", MassSourceRate);
        assert!(e.reason.contains("found kg/m^3 (a density)"), "{e}");
        assert!(e.reason.contains("expected kg/(m^3 s)"), "{e}");
        assert!(err("1 m s", Length).reason.contains("found m·s"));
        assert!(err("1 mol", Temperature).reason.contains("found mol"));
    }

    #[test]
    fn unknown_units_suggest_nearest() {
        let e = err("5.8 Mpa", Pressure);
        assert!(e.reason.contains("unknown unit 'Mpa'"), "{e}");
        assert!(e.reason.contains("did you mean 'MPa'?"), "{e}");
        assert!(err("5.8 gpa", Pressure).reason.contains("'GPa'"));
        assert!(err("1 Pas", Viscosity).reason.contains("did you mean 'Pa s'?"));
        assert!(err("1 hr", Time).reason.contains("did you mean 'h'?"));
        let e = err("1 furlong", Length);
        assert_eq!(e.reason, "unknown unit 'furlong'");
    }

    #[test]
    fn malformed_inputs_are_errors() {
        for (text, needle) in [
            ("abc", "no number"),
            ("", "empty"),
            ("   ", "empty"),
            ("MPa", "no number"),
            ("3 m^x", "integer exponent"),
            ("3 m^", "integer exponent"),
            ("3 m^2.5", "integers"),
            ("3 m^99", "too large"),
            ("3 m3", "'m^3'"),
            ("NaN", "NaN"),
            ("nan m", "NaN"),
            ("5.8.3 m", "unexpected number '.3'"),
            ("1 000 m", "unexpected number '000'"),
            ("5 m xyz", "unknown unit 'xyz'"),
            ("5 m)", "unmatched ')'"),
            ("5 m,", "unexpected character ','"),
            ("5 m *", "'*' must stand between"),
            ("5 * m", "'*' must stand between"),
            ("5 m/", "after '/'"),
            ("5 ^2", "exponent must follow"),
            ("5 (m)", "only allowed after '/'"),
            ("1e999 m", "out of range"),
            ("1 °C", "absolute"),
        ] {
            let e = err(text, Length);
            assert!(e.reason.contains(needle), "{text:?}: {e}");
        }
        for (text, needle) in [
            ("0.3 kg/m^3 s", "ambiguous"),
            ("0.3 kg/m^3/s", "only one '/'"),
            ("0.3 kg/((m^3 s))", "one level"),
            ("0.3 kg/(m^3 s", "missing ')'"),
            ("0.3 kg/()", "empty parentheses"),
            ("0.3 kg/(m^3 s)^2", "exponents on parentheses"),
            ("0.3 kg/(m^3/s)", "inside parentheses"),
        ] {
            let e = err(text, MassSourceRate);
            assert!(e.reason.contains(needle), "{text:?}: {e}");
        }
    }

    #[test]
    fn raw_quantities_from_yaml() {
        let yaml = "a: 5000\nb: 1.5e-3\nc: \"5.8 MPa\"\nd: 0.25 mm\ne: infinite\nf: .inf\ng: -3\n";
        let raw: BTreeMap<String, RawQuantity> = serde_yaml::from_str(yaml).unwrap();
        assert_eq!(raw["a"], RawQuantity::Number(5000.0));
        assert_eq!(raw["b"], RawQuantity::Number(1.5e-3));
        assert_eq!(raw["c"], RawQuantity::Text("5.8 MPa".into()));
        assert_eq!(raw["d"], RawQuantity::Text("0.25 mm".into()));
        assert_eq!(raw["e"], RawQuantity::Text("infinite".into()));
        assert_eq!(raw["a"].to_si(Time), Ok(Value::Finite(5000.0)));
        assert_eq!(raw["c"].finite_si(Pressure), Ok(5.8e6));
        assert_eq!(raw["d"].finite_si(Length), Ok(2.5e-4));
        assert_eq!(raw["e"].to_si(Length), Ok(Value::Infinite));
        assert_eq!(raw["f"].to_si(Length), Ok(Value::Infinite));
        assert_eq!(raw["g"].finite_si(Pressure), Ok(-3.0));
        let back: BTreeMap<String, RawQuantity> = serde_yaml::from_str(&serde_yaml::to_string(&raw).unwrap()).unwrap();
        assert_eq!(back, raw);
        assert!(serde_yaml::from_str::<RawQuantity>("[1, 2]").is_err());
    }

    #[test]
    fn finite_si_rejects_infinity_and_nan() {
        let e = RawQuantity::Text("inf".into()).finite_si(Length).unwrap_err();
        assert!(e.reason.contains("infinite is not allowed"), "{e}");
        let e = RawQuantity::Number(f64::INFINITY).finite_si(Length).unwrap_err();
        assert_eq!(e.text, "inf");
        let e = RawQuantity::Number(f64::NAN).to_si(Length).unwrap_err();
        assert!(e.reason.contains("NaN"));
        assert!(RawQuantity::Number(f64::NEG_INFINITY).to_si(Length).is_err());
        let boxed: Box<dyn std::error::Error> = Box::new(e);
        assert!(boxed.to_string().contains("is not a length"));
    }
}
