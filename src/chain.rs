//! An error with its causes on one line, `outer: cause: cause`, as the command line
//! prints it: errors here keep their causes as sources instead of repeating them in
//! their own message.

use std::fmt;

/// Display of an error with its sources, of any error.
pub struct Chain<'a>(pub &'a dyn std::error::Error);

impl fmt::Display for Chain<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.0)?;
        let mut cause = self.0.source();
        while let Some(c) = cause {
            write!(f, ": {c}")?;
            cause = c.source();
        }
        Ok(())
    }
}
