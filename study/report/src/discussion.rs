//! The paragraph under each of our Tables V–XII: where and why our numbers differ from
//! the paper's, written from the runs' data.

use super::data::Col;
use super::facts::setting;
use super::metrics::{Axis, ForceSource, Quantity, Signal};
use super::paper;
use super::wording::{ms, opt_time, per_arm, stat, v4};
use super::{FamilyData, Loaded};
use contact_system::Family;
use std::fmt::Write;

/// Time and value of the sample where `signal` has its largest |value| from `from` on.
fn peak(l: &Loaded, signal: Signal, source: ForceSource, from: f64) -> Option<(f64, f64)> {
    let v = signal.values(&l.run, source);
    (0..v.len())
        .filter(|&i| l.run.time[i] >= from)
        .max_by(|&a, &b| v[a].abs().total_cmp(&v[b].abs()))
        .map(|i| (l.run.time[i], v[i]))
}

/// The mean normal force error that the force law implies for a tool whose wrist moves
/// exactly as commanded (rigid tool, exact linearization): integrating
/// K̂ ẍ = k_NP (f_D − fx) − k_NV K̂ ẋ over the run gives
/// mean(f_D − fx) = K̂ (k_NV Δx + Δẋ) / (k_NP T). Returns that mean and its part per
/// metre of normal travel, K̂ k_NV / (k_NP T).
fn implied_mean_force_error(l: &Loaded) -> (f64, f64) {
    let sc = l.scenario;
    let k_np = setting(sc, "controller", "gain.kNP", 1e7);
    let k_nv = setting(sc, "controller", "gain.kNV", 1e3);
    let k_env = setting(sc, "controller", "kEnv", 1e6);
    let x = l.run.col(Col::TipX);
    let v = l.run.col(Col::TipVx);
    let n = x.len();
    let t = l.run.time[n - 1] - l.run.time[0];
    let implied = k_env * (k_nv * (x[n - 1] - x[0]) + (v[n - 1] - v[0])) / (k_np * t);
    (implied, k_env * k_nv / (k_np * t))
}

/// The paragraph under the table of `q` for `fd`'s family.
pub(super) fn discussion(fd: &FamilyData, q: Quantity) -> String {
    let fixed = fd.family == Family::Fixed;
    let p = |label: &str, i: usize| {
        paper::table(fd.family, q)
            .and_then(|t| t.row(label))
            .map(|v| format!("{:.4}", v[i]))
            .unwrap_or_else(|| "—".to_owned())
    };
    let m = ForceSource::Measured;
    let first = per_arm(fd, |l| opt_time(l.facts.first_contact));
    let fraction = per_arm(fd, |l| format!("{:.1} %", 100.0 * l.facts.contact_fraction));
    let rigid = fd.runs[0];
    let mut s = String::new();
    match q {
        Quantity::Position => {
            let start = rigid
                .map(|l| format!("({:.4}, {:.4}) m", l.facts.start.0, l.facts.start.1))
                .unwrap_or_else(|| "—".to_owned());
            let approach = per_arm(fd, |l| {
                let t = l.facts.first_contact.unwrap_or(l.scenario.stop_time);
                format!("{:.0} %", 100.0 * t / l.scenario.stop_time)
            });
            let _ = write!(
                s,
                "All three tips start at {start}, the paper's (0.3649, 0.3418) m (its min \
                 FANDPT and max FATDPT). Normal axis: our tips first touch the wall at \
                 t = {first} s (rigid / spring / spring-damper) after approaching at the \
                 speed bound, so the approach takes {approach} of the run; they are in \
                 contact for {fraction} of it. "
            );
            if fixed {
                let _ = write!(
                    s,
                    "The approach from 0.365 m to 0.5 m sets the normal statistics: FANDPT \
                     mean {} (paper {}), std {} (paper {}); TANDPT mean {} (paper {}). The \
                     paper's rigid and spring-damper tips never pass x = {} and {} m \
                     (FANDPE, TANDPE min {} and {} > 0) yet push with about 10 N, so its \
                     contact surface sits 9–11 mm before x = 0.5 m; ours is the plane \
                     x = 0.5 m (largest penetration {} mm, K_env = 1e6 N/m). ",
                    v4(stat(fd, "FANDPT", q, m), |s| s.mean),
                    p("FANDPT", 2),
                    v4(stat(fd, "FANDPT", q, m), |s| s.std),
                    p("FANDPT", 3),
                    v4(stat(fd, "TANDPT", q, m), |s| s.mean),
                    p("TANDPT", 2),
                    p("FANDPT", 0),
                    p("TANDPT", 0),
                    p("FANDPE", 1),
                    p("TANDPE", 1),
                    per_arm(fd, |l| ms(l.facts.max_penetration)),
                );
            } else {
                // A straight approach at constant speed ending at the wall at t_c, then
                // staying there, has a mean gap of gap0 t_c / (2 T).
                let implied = ["FANDPE", "SANDPE", "TANDPE"]
                    .iter()
                    .zip(fd.runs)
                    .map(|(label, l)| {
                        let paper_mean = paper::table(fd.family, q)
                            .and_then(|t| t.row(label))
                            .map(|v| v[2]);
                        match (paper_mean, l) {
                            (Some(mean), Some(l)) => {
                                let gap0 = l.run.col(Col::RefX)[0] - l.facts.start.0;
                                format!("{:.1}", 2.0 * mean * l.scenario.stop_time / gap0)
                            }
                            _ => "—".to_owned(),
                        }
                    })
                    .collect::<Vec<_>>()
                    .join(" / ");
                let _ = write!(
                    s,
                    "Then the disturbance d = A sin(2πt/T) + B, with B = 50 N > f_D = 10 N \
                     and acting only while the tip penetrates, throws the tool out at once: \
                     it bounces ({} located contact onsets), each bounce shorter than the \
                     last, and comes to rest on the wall, where δ = 0 and the gated \
                     disturbance does not act (the resting contact of README), so x stays \
                     within a fraction of a millimetre of the wall: FANDPT mean {} (paper {}), std {} (paper {}), max {} \
                     (paper {}). The paper's mean normal gaps (FANDPE, SANDPE, TANDPE mean \
                     {} / {} / {} m against our {} / {} / {}) are much larger: a tip that \
                     approached at constant speed and then stayed at the wall would have \
                     them with a first contact at t ≈ {implied} s, so the paper's tips \
                     spent far longer away from the wall than ours. ",
                    per_arm(fd, |l| l.facts.onsets.to_string()),
                    v4(stat(fd, "FANDPT", q, m), |s| s.mean),
                    p("FANDPT", 2),
                    v4(stat(fd, "FANDPT", q, m), |s| s.std),
                    p("FANDPT", 3),
                    v4(stat(fd, "FANDPT", q, m), |s| s.max),
                    p("FANDPT", 0),
                    p("FANDPE", 2),
                    p("SANDPE", 2),
                    p("TANDPE", 2),
                    v4(stat(fd, "FANDPE", q, m), |s| s.mean),
                    v4(stat(fd, "SANDPE", q, m), |s| s.mean),
                    v4(stat(fd, "TANDPE", q, m), |s| s.mean),
                );
            }
            let tddp = stat(fd, "TDDP", q, m);
            let _ = write!(
                s,
                "Tangential axis: the reference starts at y_D = 0 while the tip starts at \
                 0.3418 m, so the tip first snaps down to the reference (|y_D − y| < 1 mm \
                 from t = {} s on); that snap dominates FATDPT's mean and std in the \
                 paper's runs and ours alike. Our reference is the double-S profile of \
                 docs/model.md §5 (TDDP max {}, mean {}; paper {}, {}){}",
                per_arm(fd, |l| opt_time(l.facts.tangential_settle)),
                v4(tddp, |s| s.max),
                v4(tddp, |s| s.mean),
                p("TDDP", 0),
                p("TDDP", 2),
                if fixed {
                    format!(
                        ": with jerk 0.005 m/s³ it reaches {} m at the end of the run, more \
                         than the paper's 0.0038 m, whose TDDP and TDDV do not fit \
                         Eq. (36)'s limits (see the notes at the end).",
                        v4(tddp, |s| s.max)
                    )
                } else {
                    ", the paper's profile of Tables IX–X (0 → 0.45 m at 0.04 m/s, \
                     docs/model.md §9 item 3)."
                        .to_owned()
                }
            );
        }
        Quantity::Velocity => {
            let approach = per_arm(fd, |l| format!("{:.4}", l.facts.approach_speed));
            let _ = write!(
                s,
                "Normal velocity: before the first contact it stays at or below the approach \
                 bound (largest {approach} m/s; a compliant tool's tip adds its own \
                 oscillation on the spring to the wrist's speed), then it drops to zero at \
                 the impact and, "
            );
            if fixed {
                let _ = write!(
                    s,
                    "in contact, stays there. FANDVT max {} and min {} (paper {} and {}), std \
                     {} (paper {}): normal speeds of ±1.5 m/s over a 0.135 m gap, as in the \
                     paper, need a far higher approach bound than the 0.1 m/s that Table \
                     II's fixed gains give with ḟ = K̂_env ẋ, so the paper's normal channel \
                     did not use that force rate with those gains (docs/model.md §9 item 4). ",
                    v4(stat(fd, "FANDVT", q, m), |s| s.max),
                    v4(stat(fd, "FANDVT", q, m), |s| s.min),
                    p("FANDVT", 0),
                    p("FANDVT", 1),
                    v4(stat(fd, "FANDVT", q, m), |s| s.std),
                    p("FANDVT", 3),
                );
            } else {
                let _ = write!(
                    s,
                    "with the disturbance, bounces a few times before it comes to rest \
                     at the wall: FANDVT / SANDVT / TANDVT \
                     std {} / {} / {} (paper {} / {} / {}), FANDVT max {} (paper {}); as in \
                     the fixed case the paper's normal speeds are several times ours. ",
                    v4(stat(fd, "FANDVT", q, m), |s| s.std),
                    v4(stat(fd, "SANDVT", q, m), |s| s.std),
                    v4(stat(fd, "TANDVT", q, m), |s| s.std),
                    p("FANDVT", 3),
                    p("SANDVT", 3),
                    p("TANDVT", 3),
                    v4(stat(fd, "FANDVT", q, m), |s| s.max),
                    p("FANDVT", 0),
                );
            }
            let _ = write!(
                s,
                "Tangential velocity: the initial snap gives min FATDVT / SATDVT / TATDVT \
                 {} / {} / {} (paper {} / {} / {}). The tangential channel has the paper's \
                 gains k_TP, k_TV and start, and feedback linearization decouples it from \
                 the normal one, hence the close agreement of all tangential rows. Desired \
                 TDDV max {} (paper {}).",
                v4(stat(fd, "FATDVT", q, m), |s| s.min),
                v4(stat(fd, "SATDVT", q, m), |s| s.min),
                v4(stat(fd, "TATDVT", q, m), |s| s.min),
                p("FATDVT", 1),
                p("SATDVT", 1),
                p("TATDVT", 1),
                v4(stat(fd, "TDDV", q, m), |s| s.max),
                p("TDDV", 0),
            );
        }
        Quantity::Force => force_discussion(&mut s, fd, &first, &fraction),
        Quantity::Torque => {
            let q = Quantity::Torque;
            let at_start = per_arm(fd, |l| {
                peak(l, Signal::Torque(0), m, 0.0)
                    .map(|(t, v)| format!("{v:.1} N·m at t = {t:.3} s"))
                    .unwrap_or_else(|| "—".to_owned())
            });
            let later = per_arm(fd, |l| {
                let from = l.facts.tangential_settle.unwrap_or(0.0);
                peak(l, Signal::Torque(0), m, from)
                    .map(|(t, v)| format!("{v:.1} N·m at {t:.3} s"))
                    .unwrap_or_else(|| "—".to_owned())
            });
            let _ = write!(
                s,
                "The largest |τ1| is {at_start} (rigid / spring / spring-damper): the \
                 initial tangential error of 0.34 m times k_TP = 1e3 commands a tangential \
                 acceleration of about 340 m/s². After the snap has settled the largest |τ1| \
                 is {later}, at the impact. Our means (FAFJT {}, FASJT {} N·m) are well \
                 below the paper's ({}, {}). ",
                v4(stat(fd, "FAFJT", q, m), |s| s.mean),
                v4(stat(fd, "FASJT", q, m), |s| s.mean),
                p("FAFJT", 2),
                p("FASJT", 2),
            );
            if fixed {
                let end = per_arm(fd, |l| {
                    let n = l.run.len();
                    format!(
                        "({:.2}, {:.2})",
                        l.run.col(Col::Tau1)[n - 1],
                        l.run.col(Col::Tau2)[n - 1]
                    )
                });
                let _ = write!(
                    s,
                    "At rest against the wall at the end our torques are {end} N·m (gravity \
                     of Table I's uniform rods plus Jᵀ f_D); the paper's larger means suggest \
                     a heavier arm or tool than Table I describes. "
                );
            }
            let _ = write!(
                s,
                "FAFJT / SAFJT / TAFJT std {} / {} / {} (paper {} / {} / {}){}",
                v4(stat(fd, "FAFJT", q, m), |s| s.std),
                v4(stat(fd, "SAFJT", q, m), |s| s.std),
                v4(stat(fd, "TAFJT", q, m), |s| s.std),
                p("FAFJT", 3),
                p("SAFJT", 3),
                p("TAFJT", 3),
                if fixed {
                    ": the paper's larger stds go with its larger normal speeds (Table VI)."
                } else {
                    ": the paper's larger stds go with its larger normal speeds (Table X)."
                }
            );
        }
    }
    s
}

fn force_discussion(s: &mut String, fd: &FamilyData, first: &str, fraction: &str) {
    let fixed = fd.family == Family::Fixed;
    let q = Quantity::Force;
    let (m, t) = (ForceSource::Measured, ForceSource::Task);
    let p = |label: &str, i: usize| {
        paper::table(fd.family, q)
            .and_then(|t| t.row(label))
            .map(|v| format!("{:.4}", v[i]))
            .unwrap_or_else(|| "—".to_owned())
    };
    let after = per_arm(fd, |l| {
        l.facts
            .fx_after_contact
            .map(|s| format!("{:.2} ± {:.2}", s.mean, s.std))
            .unwrap_or_else(|| "—".to_owned())
    });
    let _ = write!(
        s,
        "(a) is the contact force: zero until the first contact (t = {first} s) and \
         whenever the tip is off the wall (it is on it {fraction} of the run); from the \
         first contact on, fx is {after} N (mean ± std). "
    );
    if let Some(rigid) = fd.runs[0] {
        let (implied, per_metre) = implied_mean_force_error(rigid);
        let paper_travel = paper::table(fd.family, q)
            .and_then(|t| t.row("FANDFE"))
            .map(|v| format!("{:.1}", 1e3 * v[2] / per_metre))
            .unwrap_or_else(|| "—".to_owned());
        let _ = write!(
            s,
            "For the rigid tool the force law itself fixes the mean error: integrating \
             K̂_env ẍ = k_NP (f_D − fx) − k_NV K̂_env ẋ over the run gives mean(f_D − fx) = \
             K̂_env (k_NV Δx + Δẋ) / (k_NP T), with Δx the normal travel, {implied:.4} N here \
             against our FANDFE mean {}. Under this law the paper's FANDFE mean of {} N \
             would mean a normal travel of only {paper_travel} mm of the {:.0} mm gap. ",
            v4(stat(fd, "FANDFE", q, m), |s| s.mean),
            p("FANDFE", 2),
            1e3 * (rigid.run.col(Col::RefX)[0] - rigid.facts.start.0),
        );
    }
    if fixed {
        let k_p = fd.runs[1]
            .or(fd.runs[2])
            .map(|l| setting(l.scenario, "robot", "tool.k", 1e3))
            .unwrap_or(1e3);
        let f_d = fd
            .runs
            .iter()
            .flatten()
            .next()
            .map(|l| l.run.col(Col::RefFx)[0])
            .unwrap_or(10.0);
        let _ = write!(
            s,
            "With a compliant tool the wrist has to travel a further f_D / K_p = {:.1} mm \
             after the tip touches, to load the spring (our largest |s| {} mm), at the speed \
             the force law allows, which is why the spring tools' force after contact \
             averages less than f_D. The paper's FANDFT min {} N says its normal force never \
             dropped below 9 N in the whole run, even while its tip (FANDPT min 0.3649 m) \
             was 0.135 m from the wall: not a contact force. ",
            1e3 * f_d / k_p,
            per_arm(fd, |l| ms(l.facts.max_compression)),
            p("FANDFT", 1),
        );
    } else {
        let _ = write!(
            s,
            "While in contact fx averages {} N: resting on the wall (δ = 0) the tip feels \
             no disturbance, and the wall carries the controller's push. The impact and the \
             bounces after it set (a)'s extremes: FANDFT / SANDFT / TANDFT max {} / {} / {} \
             N (paper {} / {} / {}), std {} / {} / {} (paper {} / {} / {}). The paper's \
             larger stds are those of a tip that keeps bouncing, as docs/model.md §7 expects; \
             the exact dynamics of the gated law does not (the step study, variable \
             environment). ",
            per_arm(fd, |l| {
                l.facts
                    .fx_while_touching
                    .map(|m| format!("{m:.1}"))
                    .unwrap_or_else(|| "—".to_owned())
            }),
            v4(stat(fd, "FANDFT", q, m), |s| s.max),
            v4(stat(fd, "SANDFT", q, m), |s| s.max),
            v4(stat(fd, "TANDFT", q, m), |s| s.max),
            p("FANDFT", 0),
            p("SANDFT", 0),
            p("TANDFT", 0),
            v4(stat(fd, "FANDFT", q, m), |s| s.std),
            v4(stat(fd, "SANDFT", q, m), |s| s.std),
            v4(stat(fd, "TANDFT", q, m), |s| s.std),
            p("FANDFT", 3),
            p("SANDFT", 3),
            p("TANDFT", 3),
        );
    }
    let tangential = Signal::Actual(Quantity::Force, Axis::Tangential);
    let peak_text = fd.runs[0]
        .and_then(|l| peak(l, tangential, t, 0.0))
        .map(|(time, v)| format!("{v:.1} N at t = {time:.3} s"))
        .unwrap_or_else(|| "—".to_owned());
    let _ = write!(
        s,
        "The tangential rows of (a) are identically zero (frictionless wall). (b), the \
         task-space force J⁻ᵀτ, has a tangential mean of FATDFT / SATDFT / TATDFT {} / {} / \
         {} N (paper {} / {} / {}), the weight the controller holds up through Ĝ, and \
         extremes (rigid: {peak_text}; paper FATDFT min {}) ",
        v4(stat(fd, "FATDFT", q, t), |s| s.mean),
        v4(stat(fd, "SATDFT", q, t), |s| s.mean),
        v4(stat(fd, "TATDFT", q, t), |s| s.mean),
        p("FATDFT", 2),
        p("SATDFT", 2),
        p("TATDFT", 2),
        p("FATDFT", 1),
    );
    if fixed {
        let _ = write!(
            s,
            "from the accelerations of the initial tangential snap: the paper's tangential \
             force has this character, which is why we take it to be (b). Its normal \
             component adds the inertial term M̂ J⁻¹ a to the measured force."
        );
    } else {
        let _ = write!(
            s,
            "from the snap and from the impact, with a std of FATDFT {} N (paper {} N).",
            v4(stat(fd, "FATDFT", q, t), |s| s.std),
            p("FATDFT", 3),
        );
    }
}
