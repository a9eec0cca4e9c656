//! Lists of variable names: joined at compile time, and looked up in a declaration.

use fmi_export::{VarType, Variable};

/// The `N` names of `parts`, one after the other: a dependency list made of the port tables
/// and a few names of the FMU's own (checked at compile time to fill exactly `N`).
pub const fn concat<const N: usize>(parts: &[&[&'static str]]) -> [&'static str; N] {
    let mut out = [""; N];
    let mut filled = 0;
    let mut part = 0;
    while part < parts.len() {
        let mut i = 0;
        while i < parts[part].len() {
            out[filled] = parts[part][i];
            filled += 1;
            i += 1;
        }
        part += 1;
    }
    assert!(filled == N, "the parts do not fill the list exactly");
    out
}

/// The declared names of the variables `handles` (type, value reference) point at, in
/// their order ("?" for a handle nothing is declared at): what an FMU's tests compare
/// with a port table.
pub fn declared_names(variables: &[Variable], handles: &[(VarType, u32)]) -> Vec<&'static str> {
    handles
        .iter()
        .map(|&(var_type, reference)| {
            variables
                .iter()
                .find(|v| v.var_type == var_type && v.value_reference == reference)
                .map_or("?", |v| v.name)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use fmi_export::{Causality::*, Variability::*};

    #[test]
    fn concat_joins_the_parts_in_order() {
        const JOINED: [&str; 3] = concat(&[&["a"], &[], &["b", "c"]]);
        assert_eq!(JOINED, ["a", "b", "c"]);
    }

    #[test]
    fn declared_names_follow_the_handles() {
        let mut a = Variable::real("a", Input, Continuous, 0.0);
        let mut b = Variable::boolean("b", Input, Discrete, false);
        a.value_reference = 0;
        b.value_reference = 0;
        assert_eq!(
            declared_names(
                &[a, b],
                &[
                    (VarType::Boolean, 0),
                    (VarType::Real, 0),
                    (VarType::Real, 1)
                ]
            ),
            ["b", "a", "?"]
        );
    }
}
