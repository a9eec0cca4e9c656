//! The `robot` FMU's shared library (`robot.so` inside `robot.fmu`): the model of
//! `fmu_robot` exported through the FMI 2.0 C functions of the export layer.

fmi_export::export_fmu!(fmu_robot::Robot);
