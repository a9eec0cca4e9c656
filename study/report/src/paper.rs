//! The paper's Tables V–XIII, transcribed from
//! `shared/paper/passive-compliant-hybrid-control.md` (the appendix). Every row is
//! `(abbreviation, [max, min, mean, std])` exactly as printed, four decimals.

use super::metrics::Quantity;
use contact_system::Family;

/// One of the paper's summary tables.
pub(crate) struct PaperTable {
    /// Roman numeral, as the paper numbers it.
    pub number: &'static str,
    pub family: Family,
    pub quantity: Quantity,
    pub rows: &'static [(&'static str, [f64; 4])],
}

impl PaperTable {
    /// The printed `[max, min, mean, std]` of row `label`.
    pub fn row(&self, label: &str) -> Option<[f64; 4]> {
        self.rows.iter().find(|(l, _)| *l == label).map(|(_, v)| *v)
    }
}

/// The paper's table for a family and quantity (Tables V–XII).
pub(crate) fn table(family: Family, quantity: Quantity) -> Option<&'static PaperTable> {
    TABLES
        .iter()
        .find(|t| t.family == family && t.quantity == quantity)
}

pub(crate) const TABLES: &[PaperTable] = &[
    PaperTable {
        number: "V",
        family: Family::Fixed,
        quantity: Quantity::Position,
        rows: &[
            ("FANDPT", [0.4913, 0.3649, 0.4691, 0.0301]),
            ("FATDPT", [0.3418, 0.0005, 0.0183, 0.0539]),
            ("SANDPT", [0.5152, 0.3589, 0.4698, 0.0294]),
            ("SATDPT", [0.3418, -0.0006, 0.0173, 0.0532]),
            ("TANDPT", [0.4888, 0.3649, 0.4714, 0.0277]),
            ("TATDPT", [0.3418, 0.0002, 0.0181, 0.0539]),
            ("NDDP", [0.5000, 0.5000, 0.5000, 0.0000]),
            ("TDDP", [0.0038, 0.0000, 0.0011, 0.0012]),
            ("FANDPE", [0.1351, 0.0087, 0.0309, 0.0301]),
            ("FATDPE", [0.0001, -0.3418, -0.0172, 0.0542]),
            ("SANDPE", [0.1411, -0.0152, 0.0302, 0.0294]),
            ("SATDPE", [0.0008, -0.3418, -0.0162, 0.0535]),
            ("TANDPE", [0.1351, 0.0112, 0.0286, 0.0277]),
            ("TATDPE", [0.0003, -0.3418, -0.0170, 0.0542]),
        ],
    },
    PaperTable {
        number: "VI",
        family: Family::Fixed,
        quantity: Quantity::Velocity,
        rows: &[
            ("FANDVT", [1.5090, -1.1984, 0.0628, 0.4364]),
            ("FATDVT", [0.0063, -2.8657, -0.1690, 0.5134]),
            ("SANDVT", [2.7744, -1.7201, 0.0616, 0.5919]),
            ("SATDVT", [0.0111, -2.9723, -0.1691, 0.5260]),
            ("TANDVT", [1.4876, -0.9164, 0.0614, 0.3792]),
            ("TATDVT", [0.0041, -2.8735, -0.1691, 0.5137]),
            ("NDDV", [0.0000, 0.0000, 0.0000, 0.0000]),
            ("TDDV", [0.0044, 0.0000, 0.0019, 0.0014]),
            ("FANDVE", [1.1984, -1.5090, -0.0628, 0.4364]),
            ("FATDVE", [2.8657, -0.0053, 0.1710, 0.5127]),
            ("SANDVE", [1.7201, -2.7744, -0.0616, 0.5919]),
            ("SATDVE", [2.9723, -0.0094, 0.1710, 0.5254]),
            ("TANDVE", [0.9164, -1.4876, -0.0614, 0.3792]),
            ("TATDVE", [2.8735, -0.0010, 0.1710, 0.5130]),
        ],
    },
    PaperTable {
        number: "VII",
        family: Family::Fixed,
        quantity: Quantity::Force,
        rows: &[
            ("FANDFT", [126.6065, 9.0895, 9.9658, 5.9508]),
            ("FATDFT", [206.2451, -396.5077, 9.6035, 27.7483]),
            ("SANDFT", [166.2597, -41.2781, 9.9640, 6.8640]),
            ("SATDFT", [119.1236, -234.0998, 9.6614, 23.0491]),
            ("TANDFT", [110.3630, -41.2781, 10.0342, 5.3665]),
            ("TATDFT", [70.7456, -268.0743, 10.0224, 17.6107]),
            ("FANDFE", [0.9105, -116.6065, 0.0342, 5.9508]),
            ("FATDFE", [396.5077, -206.2451, -9.6035, 27.7483]),
            ("SANDFE", [51.2781, -156.2597, 0.0360, 6.8640]),
            ("SATDFE", [234.0998, -119.1236, -9.6614, 23.0491]),
            ("TANDFE", [51.2781, -100.3630, -0.0342, 5.3665]),
            ("TATDFE", [268.0743, -70.7456, -10.0224, 17.6107]),
            ("NDDF", [10.0000, 10.0000, 10.0000, 0.0000]),
            ("TDDF", [0.0000, 0.0000, 0.0000, 0.0000]),
        ],
    },
    PaperTable {
        number: "VIII",
        family: Family::Fixed,
        quantity: Quantity::Torque,
        rows: &[
            ("FAFJT", [247.1739, -212.9035, 9.5243, 17.0720]),
            ("FASJT", [15.1713, -185.0754, 4.7506, 12.0428]),
            ("SAFJT", [574.1931, -444.5901, 9.8308, 30.0409]),
            ("SASJT", [28.3536, -113.3876, 4.7901, 9.3299]),
            ("TAFJT", [292.1794, -444.5901, 9.9965, 21.7362]),
            ("TASJT", [13.9580, -120.2189, 4.7703, 8.9344]),
        ],
    },
    PaperTable {
        number: "IX",
        family: Family::Variable,
        quantity: Quantity::Position,
        rows: &[
            ("FANDPT", [0.5201, 0.3649, 0.4608, 0.0311]),
            ("FATDPT", [0.4498, 0.0003, 0.1856, 0.1566]),
            ("SANDPT", [0.5190, 0.3649, 0.4781, 0.0268]),
            ("SATDPT", [0.4500, 0.0006, 0.1856, 0.1566]),
            ("TANDPT", [0.5158, 0.3649, 0.4795, 0.0251]),
            ("TATDPT", [0.4500, 0.0004, 0.1855, 0.1566]),
            ("NDDP", [0.5000, 0.5000, 0.5000, 0.0000]),
            ("TDDP", [0.4499, 0.0000, 0.1841, 0.1575]),
            ("FANDPE", [0.1351, -0.0201, 0.0392, 0.0311]),
            ("FATDPE", [0.0005, -0.3418, -0.0015, 0.0171]),
            ("SANDPE", [0.1351, -0.0190, 0.0219, 0.0268]),
            ("SATDPE", [0.0002, -0.3418, -0.0015, 0.0171]),
            ("TANDPE", [0.1351, -0.0158, 0.0205, 0.0251]),
            ("TATDPE", [0.0004, -0.3418, -0.0015, 0.0171]),
        ],
    },
    PaperTable {
        number: "X",
        family: Family::Variable,
        quantity: Quantity::Velocity,
        rows: &[
            ("FANDVT", [0.4760, -0.4640, 0.0057, 0.1855]),
            ("FATDVT", [0.0434, -2.8657, 0.0049, 0.1646]),
            ("SANDVT", [0.4787, -0.4220, 0.0057, 0.1182]),
            ("SATDVT", [0.0414, -2.8694, 0.0049, 0.1648]),
            ("TANDVT", [0.4675, -0.4261, 0.0058, 0.1093]),
            ("TATDVT", [0.0406, -2.8662, 0.0049, 0.1646]),
            ("NDDV", [0.0000, 0.0000, 0.0000, 0.0000]),
            ("TDDV", [0.0400, 0.0000, 0.0205, 0.0123]),
            ("FANDVE", [0.4640, -0.4760, -0.0057, 0.1855]),
            ("FATDVE", [2.8657, -0.0061, 0.0155, 0.1622]),
            ("SANDVE", [0.4220, -0.4787, -0.0057, 0.1182]),
            ("SATDVE", [2.8694, -0.0123, 0.0155, 0.1624]),
            ("TANDVE", [0.4261, -0.4675, -0.0058, 0.1093]),
            ("TATDVE", [2.8662, -0.0033, 0.0155, 0.1622]),
        ],
    },
    PaperTable {
        number: "XI",
        family: Family::Variable,
        quantity: Quantity::Force,
        rows: &[
            ("FANDFT", [55.1488, 0.8984, 9.7061, 17.8709]),
            ("FATDFT", [38.5998, -331.7244, 12.2286, 8.2559]),
            ("SANDFT", [78.7494, -56.5262, 9.8811, 14.5774]),
            ("SATDFT", [66.2206, -320.5760, 12.0003, 13.2934]),
            ("TANDFT", [61.8921, -56.5262, 9.8599, 13.3300]),
            ("TATDFT", [43.1012, -320.5760, 12.3972, 9.2690]),
            ("FANDFE", [9.1016, -45.1488, 0.2939, 17.8709]),
            ("FATDFE", [331.7244, -38.5998, -12.2286, 8.2559]),
            ("SANDFE", [66.5262, -68.7494, 0.1189, 14.5774]),
            ("SATDFE", [320.5760, -66.2206, -12.0003, 13.2934]),
            ("TANDFE", [66.5262, -51.8921, 0.1401, 13.3300]),
            ("TATDFE", [320.5760, -43.1012, -12.3972, 9.2690]),
            ("NDDF", [10.0000, 10.0000, 10.0000, 0.0000]),
            ("TDDF", [0.0000, 0.0000, 0.0000, 0.0000]),
        ],
    },
    PaperTable {
        number: "XII",
        family: Family::Variable,
        quantity: Quantity::Torque,
        rows: &[
            ("FAFJT", [25.2513, -205.5233, 8.4491, 4.9703]),
            ("FASJT", [20.2901, -146.9782, 5.0811, 4.7733]),
            ("SAFJT", [36.9894, -185.0529, 8.7437, 6.8265]),
            ("SASJT", [20.1395, -146.5293, 5.1873, 4.8062]),
            ("TAFJT", [26.2599, -187.3200, 8.7850, 5.5272]),
            ("TASJT", [18.8574, -146.5293, 5.1266, 4.6925]),
        ],
    },
];

/// One row of the paper's Table XIII: a standard deviation of the rigid arm against the
/// spring-damper arm.
pub(crate) struct ComparisonRow {
    pub family: Family,
    pub metric: &'static str,
    pub quantity: Quantity,
    /// Row of Tables V–XII that the metric is the std of, for the rigid arm; the
    /// spring-damper row is the same with `T` for `F`.
    pub rigid_row: &'static str,
    /// As printed: rigid, spring-damper, change in %.
    pub printed: [f64; 3],
    /// What Tables V–XII give for the same metric when the printed values are not
    /// theirs (docs/model.md §9 item 8), with the change they imply.
    pub corrected: Option<[f64; 3]>,
}

impl ComparisonRow {
    /// The spring-damper counterpart of `rigid_row`.
    pub fn spring_damper_row(&self) -> String {
        format!("T{}", &self.rigid_row[1..])
    }
}

/// Table XIII.
pub(crate) const TABLE_XIII: &[ComparisonRow] = &[
    ComparisonRow {
        family: Family::Fixed,
        metric: "Normal position-error std",
        quantity: Quantity::Position,
        rigid_row: "FANDPE",
        printed: [0.0301, 0.0277, -8.0],
        corrected: None,
    },
    ComparisonRow {
        family: Family::Fixed,
        metric: "Normal velocity-error std",
        quantity: Quantity::Velocity,
        rigid_row: "FANDVE",
        printed: [0.4364, 0.3792, -13.1],
        corrected: None,
    },
    ComparisonRow {
        family: Family::Fixed,
        metric: "Normal force-error std",
        quantity: Quantity::Force,
        rigid_row: "FANDFE",
        printed: [5.9508, 5.3665, -9.8],
        corrected: None,
    },
    ComparisonRow {
        family: Family::Fixed,
        metric: "Tangential force-error std",
        quantity: Quantity::Force,
        rigid_row: "FATDFE",
        printed: [27.7483, 17.6107, -36.5],
        corrected: None,
    },
    ComparisonRow {
        family: Family::Variable,
        metric: "Normal position-error std",
        quantity: Quantity::Position,
        rigid_row: "FANDPE",
        printed: [0.0311, 0.0251, -19.3],
        corrected: None,
    },
    ComparisonRow {
        family: Family::Variable,
        metric: "Normal velocity-error std",
        quantity: Quantity::Velocity,
        rigid_row: "FANDVE",
        printed: [0.1855, 0.1093, -41.1],
        corrected: None,
    },
    ComparisonRow {
        family: Family::Variable,
        metric: "Normal force-error std",
        quantity: Quantity::Force,
        rigid_row: "FANDFE",
        printed: [17.8709, 13.3300, -25.4],
        corrected: None,
    },
    ComparisonRow {
        family: Family::Variable,
        metric: "Tangential force-error std",
        quantity: Quantity::Force,
        rigid_row: "FATDFE",
        // Table XII's FAFJT and TAFJT std, not a force error (docs/model.md §9 item 8).
        printed: [4.9703, 5.5272, 11.2],
        corrected: Some([8.2559, 9.2690, 12.3]),
    },
];
