//! The `controller` FMU's shared library (`controller.so` inside `controller.fmu`): the model of
//! `fmu_controller` exported through the FMI 2.0 C functions of the export layer.

fmi_export::export_fmu!(fmu_controller::Controller);
