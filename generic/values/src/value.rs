//! The one value type (a parameter setting, a start value, a value read from
//! an SSP or typed on the command line) and the one reader of such values from text.

use std::fmt;

/// The FMI base type of a value (FMI 2.0 and SSP 1.0 share these three; the fourth,
/// String, is [`crate::AnyType`]'s).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Type {
    Real,
    Integer,
    Boolean,
}

impl Type {
    /// The type's name as FMI and SSP write it (`Real`, `Integer`, `Boolean`).
    pub fn as_str(self) -> &'static str {
        match self {
            Type::Real => "Real",
            Type::Integer => "Integer",
            Type::Boolean => "Boolean",
        }
    }
}

/// A value in its own type: a parameter as given to an FMU, a variable's start value.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Value {
    Real(f64),
    Integer(i32),
    Boolean(bool),
}

/// Why a text is not a value of the type asked for.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ParseError {
    /// The text as given.
    pub text: String,
    pub ty: Type,
}

impl ParseError {
    /// What is wrong, without the text: callers that quote the text their own way (an XML
    /// attribute as `name="text"`) put it in front.
    pub fn reason(&self) -> &'static str {
        match self.ty {
            Type::Real => "is not a finite number",
            // A whole number that fmi2Integer cannot hold is named as such, not as a
            // non-integer.
            Type::Integer if whole_number(self.text.trim()) => {
                "is outside the Int32 range (-2147483648 to 2147483647)"
            }
            Type::Integer => "is not an integer",
            Type::Boolean => "is not true, false, 1 or 0",
        }
    }
}

impl fmt::Display for ParseError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "'{}' {}", self.text, self.reason())
    }
}

impl std::error::Error for ParseError {}

/// Whether `text` is an optional sign and decimal digits (of any length).
fn whole_number(text: &str) -> bool {
    let digits = text.strip_prefix(['+', '-']).unwrap_or(text);
    !digits.is_empty() && digits.bytes().all(|b| b.is_ascii_digit())
}

impl Value {
    /// The type of the value.
    pub fn ty(self) -> Type {
        match self {
            Value::Real(_) => Type::Real,
            Value::Integer(_) => Type::Integer,
            Value::Boolean(_) => Type::Boolean,
        }
    }

    pub fn as_real(self) -> Option<f64> {
        match self {
            Value::Real(x) => Some(x),
            _ => None,
        }
    }

    pub fn as_integer(self) -> Option<i32> {
        match self {
            Value::Integer(i) => Some(i),
            _ => None,
        }
    }

    pub fn as_boolean(self) -> Option<bool> {
        match self {
            Value::Boolean(b) => Some(b),
            _ => None,
        }
    }

    /// `text` read as a value of type `ty`, the same way wherever a value comes as text (a
    /// `--set` on the command line, an SSP attribute, a tool's argument):
    ///
    /// - surrounding white space is ignored (XML Schema collapses it in these types);
    /// - a Real must be a finite number: a NaN or an infinity given as a parameter is
    ///   almost always a mistake, and refusing it here names the text instead of a
    ///   failure deep in a run;
    /// - an Integer is a 32-bit signed integer (FMI's `fmi2Integer`);
    /// - a Boolean is exactly what an `xs:boolean` allows (FMI and SSP XML use that type):
    ///   `true`, `false`, `1` or `0`; anything else (`yes`, `True`) is refused, since
    ///   guessing would let a typo pass as `false`.
    pub fn parse(text: &str, ty: Type) -> Result<Value, ParseError> {
        let trimmed = text.trim();
        let value = match ty {
            Type::Real => trimmed
                .parse::<f64>()
                .ok()
                .filter(|x| x.is_finite())
                .map(Value::Real),
            Type::Integer => trimmed.parse::<i32>().ok().map(Value::Integer),
            Type::Boolean => match trimmed {
                "true" | "1" => Some(Value::Boolean(true)),
                "false" | "0" => Some(Value::Boolean(false)),
                _ => None,
            },
        };
        value.ok_or_else(|| ParseError {
            text: text.to_owned(),
            ty,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn booleans_are_exactly_those_of_xml_schema() {
        for (text, b) in [("true", true), ("1", true), ("false", false), ("0", false)] {
            assert_eq!(Value::parse(text, Type::Boolean), Ok(Value::Boolean(b)));
        }
        assert_eq!(
            Value::parse(" true\n", Type::Boolean),
            Ok(Value::Boolean(true))
        );
        for bad in ["yes", "True", "TRUE", "2", "", "on", "t"] {
            let e = Value::parse(bad, Type::Boolean).unwrap_err();
            assert_eq!(e.to_string(), format!("'{bad}' is not true, false, 1 or 0"));
        }
    }

    #[test]
    fn reals_are_finite_numbers_and_integers_32_bit() {
        assert_eq!(Value::parse("1e4", Type::Real), Ok(Value::Real(1e4)));
        assert_eq!(Value::parse("-0.5 ", Type::Real), Ok(Value::Real(-0.5)));
        for bad in ["nan", "inf", "-inf", "1e400", "fast", ""] {
            let e = Value::parse(bad, Type::Real).unwrap_err();
            assert_eq!(e.to_string(), format!("'{bad}' is not a finite number"));
        }
        assert_eq!(Value::parse("-3", Type::Integer), Ok(Value::Integer(-3)));
        for bad in ["1.5", "x", "1e3", "-", ""] {
            let e = Value::parse(bad, Type::Integer).unwrap_err();
            assert_eq!(e.to_string(), format!("'{bad}' is not an integer"));
        }
        for big in ["2147483648", "-2147483649", "99999999999999999999"] {
            let e = Value::parse(big, Type::Integer).unwrap_err();
            assert_eq!(
                e.to_string(),
                format!("'{big}' is outside the Int32 range (-2147483648 to 2147483647)")
            );
        }
        assert_eq!(
            Value::parse("-2147483648", Type::Integer),
            Ok(Value::Integer(i32::MIN))
        );
    }

    #[test]
    fn a_value_knows_its_type() {
        assert_eq!(Value::Real(1.0).ty(), Type::Real);
        assert_eq!(Value::Integer(1).ty(), Type::Integer);
        assert_eq!(Value::Boolean(true).ty(), Type::Boolean);
        assert_eq!(Type::Boolean.as_str(), "Boolean");
    }
}
