//! The `fault` FMU's shared library (`fault.so` inside `fault.fmu`): the model of
//! `fmu_fault` exported through the FMI 2.0 C functions of the export layer.

fmi_export::export_fmu!(fmu_fault::Fault);
