//! The one connection type: an output of one component feeding an input of another, by
//! name, with the conversion the value goes through. A system written as a static table is
//! made of static connections (borrowed names, no conversion); a system read from
//! someone's SSP has owned names, unit conversions and the line each came from.

use std::borrow::Cow;

/// A conversion `target = factor · source + offset`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Affine {
    pub factor: f64,
    pub offset: f64,
}

impl Affine {
    pub const IDENTITY: Affine = Affine {
        factor: 1.0,
        offset: 0.0,
    };

    pub fn is_identity(&self) -> bool {
        *self == Affine::IDENTITY
    }

    pub fn apply(&self, x: f64) -> f64 {
        self.factor * x + self.offset
    }
}

/// A connection `from.0.from.1 -> to.0.to.1`.
#[derive(Clone, Debug, PartialEq)]
pub struct Connection {
    /// (component, output).
    pub from: (Cow<'static, str>, Cow<'static, str>),
    /// (component, input).
    pub to: (Cow<'static, str>, Cow<'static, str>),
    /// What the value goes through on the way (a unit conversion or an SSP linear
    /// transformation; the identity for a static table).
    pub conversion: Affine,
    /// Where the connection is declared (`file line N`), for messages; None for a static
    /// table.
    pub origin: Option<String>,
}

impl Connection {
    /// A connection of a static table: names borrowed, no conversion.
    pub const fn fixed(
        from: (&'static str, &'static str),
        to: (&'static str, &'static str),
    ) -> Connection {
        Connection {
            from: (Cow::Borrowed(from.0), Cow::Borrowed(from.1)),
            to: (Cow::Borrowed(to.0), Cow::Borrowed(to.1)),
            conversion: Affine::IDENTITY,
            origin: None,
        }
    }

    /// A plain connection `from -> to` with names of any lifetime.
    pub fn new(from: (&str, &str), to: (&str, &str)) -> Connection {
        Connection {
            from: (Cow::Owned(from.0.to_owned()), Cow::Owned(from.1.to_owned())),
            to: (Cow::Owned(to.0.to_owned()), Cow::Owned(to.1.to_owned())),
            conversion: Affine::IDENTITY,
            origin: None,
        }
    }

    /// Whether it goes from `component.output`.
    pub fn is_from(&self, component: &str, output: &str) -> bool {
        self.from.0 == component && self.from.1 == output
    }

    /// Whether it goes to `component.input`.
    pub fn is_to(&self, component: &str, input: &str) -> bool {
        self.to.0 == component && self.to.1 == input
    }

    /// `from.output -> to.input`, as messages name it (after its origin, if any).
    pub fn describe(&self) -> String {
        format!(
            "{}{}.{} -> {}.{}",
            self.origin
                .as_ref()
                .map(|o| format!("{o}: "))
                .unwrap_or_default(),
            self.from.0,
            self.from.1,
            self.to.0,
            self.to.1
        )
    }
}
