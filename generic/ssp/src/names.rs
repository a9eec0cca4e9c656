//! The names SSP 1.0 fixes: its XML namespaces, the file every package holds at its root,
//! and the MIME types of the resources a system refers to.

pub const SSD_NAMESPACE: &str = "http://ssp-standard.org/SSP1/SystemStructureDescription";
pub const SSC_NAMESPACE: &str = "http://ssp-standard.org/SSP1/SystemStructureCommon";
pub const SSV_NAMESPACE: &str = "http://ssp-standard.org/SSP1/SystemStructureParameterValues";
pub const SSM_NAMESPACE: &str = "http://ssp-standard.org/SSP1/SystemStructureParameterMapping";
pub const SSB_NAMESPACE: &str = "http://ssp-standard.org/SSP1/SystemStructureSignalDictionary";
/// The namespace OMSimulator uses for its annotations.
pub const OMS_NAMESPACE: &str =
    "https://raw.githubusercontent.com/OpenModelica/OMSimulator/master/schema/oms.xsd";
/// The `type` of OMSimulator's `ssc:Annotation`.
pub const OMS_ANNOTATION_TYPE: &str = "org.openmodelica";

/// The SSD every SSP must hold at its root.
pub const SSD_FILE: &str = "SystemStructure.ssd";

/// The MIME type of an FMU component's source.
pub const FMU_MIME_TYPE: &str = "application/x-fmu-sharedlibrary";
/// The MIME type of a parameter set (`.ssv`).
pub const PARAMETER_SET_MIME_TYPE: &str = "application/x-ssp-parameter-set";
/// The MIME type of a parameter mapping (`.ssm`).
pub const PARAMETER_MAPPING_MIME_TYPE: &str = "application/x-ssp-parameter-mapping";
