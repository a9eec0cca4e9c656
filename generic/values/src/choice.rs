//! The one table of an enumeration-like Integer parameter.
//!
//! An enum such as a contact law is a plain Rust enum in a model's physics and an Integer
//! parameter with a few allowed values in an FMU. [`choice_enum!`] writes the enum, its
//! [`Choice`] table (value and name of each variant), its `TryFrom<i32>` and its refusal
//! from one list, so that the physics, the FMU declaration (choices, min and max) and the
//! error message cannot disagree.

/// An enum whose variants are the allowed values of an Integer parameter.
pub trait Choice: Copy + 'static {
    /// Each variant's value and name, in declaration order.
    const TABLE: &'static [(i32, &'static str)];
    /// The smallest and the largest value of the table.
    const MIN: i32 = bound(Self::TABLE, false);
    const MAX: i32 = bound(Self::TABLE, true);

    /// The variant of `value`, if it is one.
    fn from_value(value: i32) -> Option<Self>;

    /// The value of the variant.
    fn value(self) -> i32;

    /// The variant's name in the table.
    fn name(self) -> &'static str {
        let value = self.value();
        Self::TABLE
            .iter()
            .find(|(v, _)| *v == value)
            .map_or("", |(_, n)| n)
    }
}

/// The rule a value outside `table` breaks, e.g. "must be 0 (rigid), 1 (spring) or 2
/// (spring-damper)": the one wording of every refused choice.
pub fn rule(table: &[(i32, &str)]) -> String {
    let each: Vec<String> = table.iter().map(|(v, n)| format!("{v} ({n})")).collect();
    match each.split_last() {
        None => "must be a declared choice (none is declared)".to_owned(),
        Some((last, [])) => format!("must be {last}"),
        Some((last, rest)) => format!("must be {} or {last}", rest.join(", ")),
    }
}

const fn bound(table: &[(i32, &str)], largest: bool) -> i32 {
    assert!(!table.is_empty(), "a choice table needs at least one entry");
    let mut best = table[0].0;
    let mut i = 1;
    while i < table.len() {
        let v = table[i].0;
        if (largest && v > best) || (!largest && v < best) {
            best = v;
        }
        i += 1;
    }
    best
}

/// Declares an enum and its [`Choice`] table from one list of `Variant = value => "name"`.
///
/// The enum is `#[repr(i32)]` and derives `Clone, Copy, Debug, PartialEq, Eq, Hash`; other
/// attributes (docs, `#[derive(Default)]` with `#[default]` on a variant) pass through.
/// `TryFrom<i32>` gives the variant or the rejected value back.
///
/// ```
/// fmi_values::choice_enum! {
///     /// Where the sensor sits.
///     #[derive(Default)]
///     pub enum Location {
///         /// At the tip.
///         #[default]
///         Tip = 0 => "tool tip",
///         Wrist = 1 => "wrist",
///     }
/// }
/// use fmi_values::Choice;
/// assert_eq!(Location::TABLE, &[(0, "tool tip"), (1, "wrist")]);
/// assert_eq!(Location::try_from(1), Ok(Location::Wrist));
/// assert_eq!(Location::try_from(2), Err(2));
/// assert_eq!((Location::MIN, Location::MAX), (0, 1));
/// ```
#[macro_export]
macro_rules! choice_enum {
    (
        $(#[$attr:meta])*
        $vis:vis enum $name:ident {
            $( $(#[$vattr:meta])* $variant:ident = $value:literal => $text:literal ),+ $(,)?
        }
    ) => {
        $(#[$attr])*
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
        #[repr(i32)]
        $vis enum $name {
            $( $(#[$vattr])* $variant = $value ),+
        }

        impl $crate::Choice for $name {
            const TABLE: &'static [(i32, &'static str)] = &[ $( ($value, $text) ),+ ];

            fn from_value(value: i32) -> ::core::option::Option<Self> {
                match value {
                    $( $value => ::core::option::Option::Some(Self::$variant), )+
                    _ => ::core::option::Option::None,
                }
            }

            fn value(self) -> i32 {
                self as i32
            }
        }

        impl ::core::convert::TryFrom<i32> for $name {
            /// The rejected value.
            type Error = i32;

            fn try_from(value: i32) -> ::core::result::Result<Self, i32> {
                <Self as $crate::Choice>::from_value(value).ok_or(value)
            }
        }
    };
}

#[cfg(test)]
mod tests {
    use super::*;

    choice_enum! {
        /// Out of order and with a gap, to test the range.
        enum Odd {
            Three = 3 => "three",
            MinusOne = -1 => "minus one",
            Seven = 7 => "seven",
        }
    }

    choice_enum! {
        enum Single {
            Only = 0 => "only",
        }
    }

    #[test]
    fn the_table_gives_range_conversion_and_names() {
        assert_eq!(Odd::TABLE, &[(3, "three"), (-1, "minus one"), (7, "seven")]);
        assert_eq!((Odd::MIN, Odd::MAX), (-1, 7));
        for &(value, name) in Odd::TABLE {
            let odd = Odd::try_from(value).unwrap();
            assert_eq!(odd.value(), value);
            assert_eq!(odd.name(), name);
        }
        for gap in [-2, 0, 1, 2, 4, 5, 6, 8, i32::MIN, i32::MAX] {
            assert_eq!(Odd::try_from(gap), Err(gap));
            assert!(Odd::from_value(gap).is_none());
        }
        assert_eq!((Single::MIN, Single::MAX), (0, 0));
        assert_eq!(Single::Only.name(), "only");
    }

    #[test]
    fn the_rule_lists_every_value_with_its_name() {
        assert_eq!(
            rule(Odd::TABLE),
            "must be 3 (three), -1 (minus one) or 7 (seven)"
        );
        assert_eq!(rule(Single::TABLE), "must be 0 (only)");
        assert_eq!(rule(&[(0, "a"), (1, "b")]), "must be 0 (a) or 1 (b)");
    }
}
