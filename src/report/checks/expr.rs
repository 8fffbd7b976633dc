//! The arithmetic expressions of `bounds` checks: a tokenizer, a recursive-descent parser
//! and `Expr`, evaluated per case on the summary's numeric columns.
//!
//! ```text
//! expr := term (('+'|'-') term)*; term := unary (('*'|'/') unary)*;
//! unary := ('-'|'+') unary | primary; primary := number | name | '`'name'`' | '(' expr ')'
//! ```

/// A parsed expression over column names.
#[derive(Debug, Clone, PartialEq)]
pub(super) enum Expr {
    Num(f64),
    Col(String),
    Neg(Box<Expr>),
    Bin(Box<Expr>, char, Box<Expr>),
}

impl Expr {
    /// Column names in order of appearance (repeats kept).
    pub(super) fn columns(&self) -> Vec<&str> {
        match self {
            Expr::Num(_) => vec![],
            Expr::Col(c) => vec![c.as_str()],
            Expr::Neg(e) => e.columns(),
            Expr::Bin(a, _, b) => [a.columns(), b.columns()].concat(),
        }
    }

    /// Value for one row; `None` if a column value is missing. Division by zero gives ±inf/NaN, which
    /// fails any bound.
    pub(super) fn eval(&self, col: &dyn Fn(&str) -> Option<f64>) -> Option<f64> {
        Some(match self {
            Expr::Num(x) => *x,
            Expr::Col(c) => col(c)?,
            Expr::Neg(e) => -e.eval(col)?,
            Expr::Bin(a, op, b) => {
                let (a, b) = (a.eval(col)?, b.eval(col)?);
                match op {
                    '+' => a + b,
                    '-' => a - b,
                    '*' => a * b,
                    _ => a / b,
                }
            }
        })
    }
}

#[derive(Debug, Clone, PartialEq)]
enum Tok {
    Num(f64),
    Name(String),
    Op(char),
}

fn tokenize(s: &str) -> Result<Vec<(Tok, usize)>, String> {
    let c: Vec<char> = s.chars().collect();
    let mut out = Vec::new();
    let mut i = 0;
    while i < c.len() {
        let start = i;
        let ch = c[i];
        if ch.is_whitespace() {
            i += 1;
        } else if ch.is_ascii_digit() || (ch == '.' && c.get(i + 1).is_some_and(|d| d.is_ascii_digit())) {
            while i < c.len() && (c[i].is_ascii_digit() || c[i] == '.') {
                i += 1;
            }
            if i < c.len() && (c[i] == 'e' || c[i] == 'E') {
                let j = if matches!(c.get(i + 1), Some('+' | '-')) {
                    i + 2
                } else {
                    i + 1
                };
                if c.get(j).is_some_and(|d| d.is_ascii_digit()) {
                    i = j;
                    while i < c.len() && c[i].is_ascii_digit() {
                        i += 1;
                    }
                }
            }
            let text: String = c[start..i].iter().collect();
            let x = text
                .parse::<f64>()
                .map_err(|_| format!("bad number '{text}' at position {start}"))?;
            out.push((Tok::Num(x), start));
        } else if ch.is_alphabetic() || ch == '_' {
            while i < c.len() && (c[i].is_alphanumeric() || c[i] == '_' || c[i] == '.') {
                i += 1;
            }
            out.push((Tok::Name(c[start..i].iter().collect()), start));
        } else if ch == '`' {
            let end = c[i + 1..]
                .iter()
                .position(|&d| d == '`')
                .ok_or(format!("unclosed '`' at position {start}"))?;
            out.push((Tok::Name(c[i + 1..i + 1 + end].iter().collect()), start));
            i += end + 2;
        } else if "+-*/()".contains(ch) {
            out.push((Tok::Op(ch), start));
            i += 1;
        } else {
            return Err(format!("unexpected character '{ch}' at position {start}"));
        }
    }
    Ok(out)
}

struct Parser {
    toks: Vec<(Tok, usize)>,
    pos: usize,
    len: usize,
}

impl Parser {
    fn peek_op(&self) -> Option<char> {
        match self.toks.get(self.pos) {
            Some((Tok::Op(c), _)) => Some(*c),
            _ => None,
        }
    }

    fn here(&self) -> String {
        match self.toks.get(self.pos) {
            Some((_, p)) => format!("position {p}"),
            None => format!("end (position {})", self.len),
        }
    }

    fn expr(&mut self) -> Result<Expr, String> {
        let mut e = self.term()?;
        while let Some(op @ ('+' | '-')) = self.peek_op() {
            self.pos += 1;
            e = Expr::Bin(Box::new(e), op, Box::new(self.term()?));
        }
        Ok(e)
    }

    fn term(&mut self) -> Result<Expr, String> {
        let mut e = self.unary()?;
        while let Some(op @ ('*' | '/')) = self.peek_op() {
            self.pos += 1;
            e = Expr::Bin(Box::new(e), op, Box::new(self.unary()?));
        }
        Ok(e)
    }

    fn unary(&mut self) -> Result<Expr, String> {
        match self.peek_op() {
            Some('-') => {
                self.pos += 1;
                Ok(Expr::Neg(Box::new(self.unary()?)))
            }
            Some('+') => {
                self.pos += 1;
                self.unary()
            }
            _ => self.primary(),
        }
    }

    fn primary(&mut self) -> Result<Expr, String> {
        let at = self.here();
        let tok = self.toks.get(self.pos).map(|t| t.0.clone());
        self.pos += 1;
        match tok {
            Some(Tok::Num(x)) => Ok(Expr::Num(x)),
            Some(Tok::Name(n)) => Ok(Expr::Col(n)),
            Some(Tok::Op('(')) => {
                let e = self.expr()?;
                if self.peek_op() != Some(')') {
                    return Err(format!("expected ')' at {}", self.here()));
                }
                self.pos += 1;
                Ok(e)
            }
            Some(Tok::Op(c)) => Err(format!("expected a number, column or '(' at {at}, found '{c}'")),
            None => Err(format!("expected a number, column or '(' at {at}")),
        }
    }
}

/// Parses a whole expression; the error names the position.
pub(super) fn parse_expr(s: &str) -> Result<Expr, String> {
    let toks = tokenize(s)?;
    if toks.is_empty() {
        return Err("empty expression".into());
    }
    let mut p = Parser {
        toks,
        pos: 0,
        len: s.chars().count(),
    };
    let e = p.expr()?;
    if p.pos < p.toks.len() {
        return Err(format!("unexpected token at {}", p.here()));
    }
    Ok(e)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn expression_parsing_and_precedence() {
        let ev = |s: &str| {
            let e = parse_expr(s).unwrap();
            e.eval(&|c| match c {
                "a" => Some(2.0),
                "b_1" => Some(3.0),
                "x.y" => Some(10.0),
                "odd name" => Some(7.0),
                _ => None,
            })
        };
        assert_eq!(ev("1 + 2 * 3"), Some(7.0));
        assert_eq!(ev("(1 + 2) * 3"), Some(9.0));
        assert_eq!(ev("10 - 4 - 3"), Some(3.0));
        assert_eq!(ev("8 / 4 / 2"), Some(1.0));
        assert_eq!(ev("-2 * -3"), Some(6.0));
        assert_eq!(ev("-(1 + 2)"), Some(-3.0));
        assert_eq!(ev("--a"), Some(2.0));
        assert_eq!(ev("a - -b_1"), Some(5.0));
        assert_eq!(ev("a*b_1 - x.y/a"), Some(1.0));
        assert_eq!(ev("1.5e1 + .5 + 2E-1"), Some(15.7));
        assert_eq!(ev("`odd name` + 1"), Some(8.0));
        assert_eq!(ev("a + missing"), None);
        assert!(ev("1 / 0").unwrap().is_infinite());
        assert_eq!(parse_expr("a + b_1 * a").unwrap().columns(), vec!["a", "b_1", "a"]);
        for bad in ["", "1 +", "(1 + 2", "1 2", "a $ b", "* 3", "`open", "1 + ()"] {
            assert!(parse_expr(bad).is_err(), "{bad:?} should not parse");
        }
        assert_eq!(parse_expr("(1 + 2").unwrap_err(), "expected ')' at end (position 6)");
        assert_eq!(
            parse_expr("a $ b").unwrap_err(),
            "unexpected character '$' at position 2"
        );
    }
}
