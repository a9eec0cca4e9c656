//! The paper's tables and figures from the scenario CSVs.
