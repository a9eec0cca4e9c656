//! The `environment` FMU's shared library (`environment.so` inside `environment.fmu`): the model of
//! `fmu_environment` exported through the FMI 2.0 C functions of the export layer.

fmi_export::export_fmu!(fmu_environment::Environment);
