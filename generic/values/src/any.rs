//! A value and a type of any of FMI 2.0's four base types, as a master reads them from
//! text and files and hands them to an FMU.

use crate::value::{ParseError, Type, Value};

/// The type of a variable as a master moves it: a [`Type`], or String.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum AnyType {
    Scalar(Type),
    String,
}

impl AnyType {
    /// The type's name as FMI and SSP write it.
    pub fn as_str(self) -> &'static str {
        match self {
            AnyType::Scalar(ty) => ty.as_str(),
            AnyType::String => "String",
        }
    }

    /// The Real, Integer or Boolean type, if it is one.
    pub fn scalar(self) -> Option<Type> {
        match self {
            AnyType::Scalar(ty) => Some(ty),
            AnyType::String => None,
        }
    }
}

impl From<Type> for AnyType {
    fn from(ty: Type) -> AnyType {
        AnyType::Scalar(ty)
    }
}

/// A value of any of the four types: a `--set` read by the variable's type, a parameter
/// of an `.ssv`, a value written to an FMU. Types of their own beside [`Value`] and
/// [`Type`] because a String owns its text: `Value` stays `Copy` and fits the `const`
/// tables of the FMU side (start values, scenarios, bounds), and the FMU export layer's
/// variables stay the three types it implements, while what a master reads from text and
/// files may be a String.
#[derive(Clone, Debug, PartialEq)]
pub enum AnyValue {
    /// A Real, an Integer or a Boolean.
    Scalar(Value),
    /// A String, as given (no white space trimmed: it is part of the text).
    String(String),
}

impl AnyValue {
    /// The type of the value.
    pub fn ty(&self) -> AnyType {
        match self {
            AnyValue::Scalar(v) => AnyType::Scalar(v.ty()),
            AnyValue::String(_) => AnyType::String,
        }
    }

    /// The Real, Integer or Boolean, if it is one.
    pub fn scalar(&self) -> Option<Value> {
        match self {
            AnyValue::Scalar(v) => Some(*v),
            AnyValue::String(_) => None,
        }
    }

    /// `text` read as a value of type `ty`: a String is the text as it is, any other type
    /// is read by [`Value::parse`] (the one reader of numbers and Booleans).
    pub fn parse(text: &str, ty: AnyType) -> Result<AnyValue, ParseError> {
        match ty {
            AnyType::String => Ok(AnyValue::String(text.to_owned())),
            AnyType::Scalar(ty) => Value::parse(text, ty).map(AnyValue::Scalar),
        }
    }
}

impl From<Value> for AnyValue {
    fn from(v: Value) -> AnyValue {
        AnyValue::Scalar(v)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_string_is_its_text_and_the_others_are_read_as_values() {
        assert_eq!(
            AnyValue::parse(" two words ", AnyType::String),
            Ok(AnyValue::String(" two words ".to_owned()))
        );
        assert_eq!(
            AnyValue::parse("3", Type::Integer.into()),
            Ok(AnyValue::Scalar(Value::Integer(3)))
        );
        assert_eq!(
            AnyValue::parse("3", AnyType::String).unwrap().ty(),
            AnyType::String
        );
        assert!(AnyValue::parse("yes", Type::Boolean.into()).is_err());
        assert_eq!(
            AnyValue::from(Value::Real(1.5)).scalar(),
            Some(Value::Real(1.5))
        );
        assert_eq!(AnyValue::String(String::new()).scalar(), None);
        assert_eq!(AnyType::String.as_str(), "String");
        assert_eq!(AnyType::from(Type::Real).scalar(), Some(Type::Real));
    }
}
