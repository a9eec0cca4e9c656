//! The connections of a system checked against its FMUs (an output to an input of the
//! same type, each input fed once, a conversion only between Reals) and resolved to value
//! references.

use super::spec::{Affine, Connection};
use crate::MasterError;
use crate::fmu::{Fmu, Kind};
use crate::order::Link;
use fmi_rs::model_description::fmi2::Causality;

/// One checked connection: its type, the source and destination value references, the
/// conversion on the way.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Wire {
    pub kind: Kind,
    pub from_ref: u32,
    pub to_ref: u32,
    pub conversion: Affine,
}

/// The links between the loaded `fmus` that `connections` make, and the wire of each (in
/// the same order), or an error naming the connection at fault.
pub(crate) fn wire(
    fmus: &[Fmu],
    connections: &[Connection],
) -> Result<(Vec<Link>, Vec<Wire>), MasterError> {
    let index = |name: &str| {
        fmus.iter()
            .position(|f| f.name == name)
            .ok_or_else(|| MasterError(format!("a connection names unknown component '{name}'")))
    };
    let mut links = Vec::new();
    let mut wires = Vec::new();
    for connection in connections {
        let ((from, output), (to, input)) = (&connection.from, &connection.to);
        let what = connection.describe();
        let (a, b) = (
            index(from).map_err(|e| MasterError(format!("connection {what}: {e}")))?,
            index(to).map_err(|e| MasterError(format!("connection {what}: {e}")))?,
        );
        let out = fmus[a]
            .variable(output)
            .map_err(|e| MasterError(format!("connection {what}: {e}")))?;
        let inp = fmus[b]
            .variable(input)
            .map_err(|e| MasterError(format!("connection {what}: {e}")))?;
        if out.causality != Causality::Output {
            return Err(MasterError(format!(
                "connection {what}: `{from}.{output}` is not an output (causality {:?})",
                out.causality
            )));
        }
        if inp.causality != Causality::Input {
            return Err(MasterError(format!(
                "connection {what}: `{to}.{input}` is not an input (causality {:?})",
                inp.causality
            )));
        }
        if out.kind != inp.kind {
            return Err(MasterError(format!(
                "connection {what}: type mismatch ({} to {})",
                out.kind.as_str(),
                inp.kind.as_str()
            )));
        }
        let Some(kind) = out.kind.scalar() else {
            return Err(MasterError(format!(
                "connection {what}: a String connection, which the master does not move \
                 (it records String outputs and sets String parameters and inputs)"
            )));
        };
        if !connection.conversion.is_identity() && kind != Kind::Real {
            return Err(MasterError(format!(
                "connection {what}: a conversion applies only to Real variables"
            )));
        }
        if let Some(j) = links
            .iter()
            .position(|l: &Link| l.to.0 == b && l.to.1 == *input)
        {
            let l: &Link = &links[j];
            return Err(MasterError(format!(
                "input {to}.{input} is connected twice (from {}.{} and {from}.{output})",
                fmus[l.from.0].name, l.from.1
            )));
        }
        links.push(Link {
            from: (a, output.to_string()),
            to: (b, input.to_string()),
        });
        wires.push(Wire {
            kind,
            from_ref: out.value_reference,
            to_ref: inp.value_reference,
            conversion: connection.conversion,
        });
    }
    Ok((links, wires))
}
