//! OMSimulator's annotation (`ssc:Annotation type="org.openmodelica"`): SSP 1.0 has no
//! communication step and no result settings, so OMSimulator keeps them here, and other
//! readers (this one among them) take the step from it.

use crate::SspError;
use crate::names::OMS_ANNOTATION_TYPE;
use crate::schema::{Tag, attr, oms, ssc};
use crate::xml::{Element, Node};

/// `oms:SimulationInformation`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SimulationInformation {
    /// The result file OMSimulator writes (in a DefaultExperiment's annotation).
    pub result_file: Option<String>,
    /// Spacing of the result file's rows (s).
    pub logging_interval: Option<f64>,
    pub fixed_step_master: Option<FixedStepMaster>,
}

/// `oms:FixedStepMaster`: the fixed communication step of a system.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct FixedStepMaster {
    pub description: Option<String>,
    pub step_size: Option<f64>,
}

/// The simulation information of the first OpenModelica annotation among the children of
/// `annotations` (an `ssd:Annotations`), if any. What else OMSimulator keeps there is not
/// read: an annotation is a tool's own business.
pub(crate) fn read(annotations: &Element) -> Result<Option<SimulationInformation>, SspError> {
    let Some(annotation) = annotations
        .children()
        .find(|a| a.attribute(attr::TYPE) == Some(OMS_ANNOTATION_TYPE))
    else {
        return Ok(None);
    };
    let mut read = SimulationInformation::default();
    if let Some(info) = annotation.descendant(oms::SIMULATION_INFORMATION.name) {
        read.result_file = info.attribute(attr::RESULT_FILE).map(str::to_owned);
        read.logging_interval = info.real(attr::LOGGING_INTERVAL)?;
    }
    if let Some(master) = annotation.descendant(oms::FIXED_STEP_MASTER.name) {
        read.fixed_step_master = Some(FixedStepMaster {
            description: master.attribute(attr::DESCRIPTION).map(str::to_owned),
            step_size: master.real(attr::STEP_SIZE)?,
        });
    }
    Ok(Some(read))
}

/// `parent` with `wrapper` (an `ssd:Annotations`) holding the annotation of `information`,
/// if there is one.
pub(crate) fn node(
    parent: Node,
    wrapper: Tag,
    information: Option<&SimulationInformation>,
) -> Node {
    let Some(information) = information else {
        return parent;
    };
    let info = Node::new(oms::SIMULATION_INFORMATION)
        .optional(attr::RESULT_FILE, information.result_file.as_ref())
        .optional(attr::LOGGING_INTERVAL, information.logging_interval)
        .children(information.fixed_step_master.as_ref().map(|master| {
            Node::new(oms::FIXED_STEP_MASTER)
                .optional(attr::DESCRIPTION, master.description.as_ref())
                .optional(attr::STEP_SIZE, master.step_size)
        }));
    parent.child(
        Node::new(wrapper).child(
            Node::new(ssc::ANNOTATION)
                .attribute(attr::TYPE, OMS_ANNOTATION_TYPE)
                .child(Node::new(oms::ANNOTATIONS).child(info)),
        ),
    )
}
