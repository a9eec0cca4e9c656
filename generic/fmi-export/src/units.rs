//! The SI units the FMUs use, with their base-unit exponents and display units.

/// One unit of the modelDescription's `UnitDefinitions`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct UnitDef {
    pub name: &'static str,
    /// Exponents of kg, m, s, rad.
    pub kg: i32,
    pub m: i32,
    pub s: i32,
    pub rad: i32,
    /// Display units: (name, factor, offset) with display = factor * value + offset.
    pub display: &'static [(&'static str, f64, f64)],
}

const DEG: f64 = 180.0 / std::f64::consts::PI;

const fn unit(name: &'static str, kg: i32, m: i32, s: i32, rad: i32) -> UnitDef {
    UnitDef {
        name,
        kg,
        m,
        s,
        rad,
        display: &[],
    }
}

/// Every unit a variable may name; a variable with any other unit fails generation.
pub const UNITS: &[UnitDef] = &[
    unit("s", 0, 0, 1, 0),
    UnitDef {
        display: &[("mm", 1000.0, 0.0)],
        ..unit("m", 0, 1, 0, 0)
    },
    UnitDef {
        display: &[("mm/s", 1000.0, 0.0)],
        ..unit("m/s", 0, 1, -1, 0)
    },
    unit("m/s2", 0, 1, -2, 0),
    unit("m/s3", 0, 1, -3, 0),
    unit("m2", 0, 2, 0, 0),
    UnitDef {
        display: &[("deg", DEG, 0.0)],
        ..unit("rad", 0, 0, 0, 1)
    },
    UnitDef {
        display: &[("deg/s", DEG, 0.0)],
        ..unit("rad/s", 0, 0, -1, 1)
    },
    unit("kg", 1, 0, 0, 0),
    unit("kg.m2", 1, 2, 0, 0),
    unit("N", 1, 1, -2, 0),
    unit("N.m", 1, 2, -2, 0),
    unit("N/s", 1, 1, -3, 0),
    unit("N.m/s", 1, 2, -3, 0),
    unit("N.m/rad", 1, 2, -2, -1),
    unit("N/m", 1, 0, -2, 0),
    unit("N.s/m", 1, 0, -1, 0),
    unit("N.m.s/rad", 1, 2, -1, -1),
    unit("J", 1, 2, -2, 0),
    unit("W", 1, 2, -3, 0),
    unit("1/s", 0, 0, -1, 0),
    unit("1/s2", 0, 0, -2, 0),
];

/// The unit named `name`, if the table has it.
pub fn find(name: &str) -> Option<&'static UnitDef> {
    UNITS.iter().find(|u| u.name == name)
}
