//! The floating-point environment around a plugin call: saved before, restored after, and
//! a change reported as a contract violation. A plugin that leaves the rounding mode at +∞
//! or flush-to-zero set would otherwise change surfbench's own numbers after it returns.
//! On x86_64 the environment is SSE's MXCSR (rounding, FTZ, DAZ, exception masks; the
//! sticky exception flags are not part of the contract and are ignored) and the x87 control
//! word; on other targets `fegetenv`/`fesetenv` are not wrapped and nothing is checked.

/// The floating-point control state of this thread.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FpEnv {
    mxcsr: u32,
    x87: u16,
}

/// MXCSR's control bits: exception masks (7–12), rounding (13–14), FTZ (15), DAZ (6).
const MXCSR_CONTROL: u32 = 0xffc0;

impl FpEnv {
    /// The current control state.
    #[inline(always)]
    pub fn save() -> FpEnv {
        #[cfg(target_arch = "x86_64")]
        {
            let mut mxcsr: u32 = 0;
            let mut x87: u16 = 0;
            // SAFETY: stmxcsr and fnstcw store 4 and 2 bytes to our own locals.
            unsafe {
                std::arch::asm!("stmxcsr [{}]", in(reg) &mut mxcsr, options(nostack, preserves_flags));
                std::arch::asm!("fnstcw [{}]", in(reg) &mut x87, options(nostack, preserves_flags));
            }
            FpEnv { mxcsr, x87 }
        }
        #[cfg(not(target_arch = "x86_64"))]
        FpEnv { mxcsr: 0, x87: 0 }
    }

    /// Make `self` the current control state again.
    pub fn restore(self) {
        #[cfg(target_arch = "x86_64")]
        // SAFETY: ldmxcsr and fldcw load a state that `save` read on this machine.
        unsafe {
            std::arch::asm!("ldmxcsr [{}]", in(reg) &self.mxcsr, options(nostack, preserves_flags));
            std::arch::asm!("fldcw [{}]", in(reg) &self.x87, options(nostack, preserves_flags));
        }
    }

    /// What changed from `before` to `self`, in words; None when nothing did.
    pub fn changed_from(self, before: FpEnv) -> Option<String> {
        let (a, b) = (before.mxcsr & MXCSR_CONTROL, self.mxcsr & MXCSR_CONTROL);
        let mut what = vec![];
        if (a ^ b) & 0x6000 != 0 {
            let mode = ["to nearest", "toward −∞", "toward +∞", "toward zero"][((b >> 13) & 3) as usize];
            what.push(format!("the rounding mode ({mode})"));
        }
        if (a ^ b) & 0x8000 != 0 {
            what.push("flush-to-zero".to_string());
        }
        if (a ^ b) & 0x0040 != 0 {
            what.push("denormals-are-zero".to_string());
        }
        if (a ^ b) & 0x1f80 != 0 {
            what.push("the exception masks".to_string());
        }
        if before.x87 != self.x87 {
            what.push(format!("the x87 control word ({:#06x} → {:#06x})", before.x87, self.x87));
        }
        (!what.is_empty()).then(|| {
            format!(
                "changed the floating-point environment: {} (MXCSR {:#010x} → {:#010x}); surfbench restored it",
                what.join(", "),
                before.mxcsr,
                self.mxcsr
            )
        })
    }
}

thread_local! {
    /// This thread's environment as surfbench keeps it, read once: surfbench's own code never
    /// changes it, and a plugin's change is undone before the next call.
    static OURS: std::cell::Cell<Option<FpEnv>> = const { std::cell::Cell::new(None) };
}

thread_local! {
    /// Inside [`checked_once`]: the calls' own checks are left to its one check.
    static DEFERRED: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
}

/// The environment surfbench keeps on this thread (read at its first plugin call).
fn ours() -> FpEnv {
    OURS.with(|c| {
        c.get().unwrap_or_else(|| {
            let e = FpEnv::save();
            c.set(Some(e));
            e
        })
    })
}

/// Compare the environment with `before`; a change is restored and recorded as a violation of
/// this thread's current call.
fn check(before: FpEnv) {
    if let Some(why) = FpEnv::save().changed_from(before) {
        // The control state as surfbench keeps it (the sticky flags with it: not part of the
        // contract, and never read).
        before.restore();
        super::violation(why);
    }
}

/// Run `f` (a plugin call) and compare the environment after it with the one surfbench keeps
/// (read once per thread, so one read per call: the read, ~7 ns, is most of the ABI path's
/// cost); a change is restored and recorded as a violation of this thread's current call.
#[inline(always)]
pub fn guarded<T>(f: impl FnOnce() -> T) -> T {
    if DEFERRED.with(std::cell::Cell::get) {
        return f();
    }
    let before = ours();
    let out = f();
    check(before);
    out
}

/// Run `f`, many plugin calls whose answers are not kept (the solver table's timing loop),
/// with the environment checked once after all of them instead of after each: a plugin that
/// changes it is still caught and the change undone before surfbench computes anything it
/// keeps, and the calls are timed without the guard's read. Every judged call keeps its own
/// check ([`guarded`]).
pub fn checked_once<T>(f: impl FnOnce() -> T) -> T {
    let before = ours();
    let was = DEFERRED.with(|d| d.replace(true));
    let out = f();
    DEFERRED.with(|d| d.set(was));
    check(before);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[cfg(target_arch = "x86_64")]
    #[test]
    fn a_changed_rounding_mode_is_seen_and_restored() {
        let before = FpEnv::save();
        super::super::take_violations();
        // (Arithmetic inside the closure would prove nothing: LLVM assumes the default
        // environment and may move it across the asm. The C plugins of tests/all/plugins.rs
        // change it for real.)
        guarded(|| {
            let up = FpEnv { mxcsr: (before.mxcsr & !0x6000) | 0x4000 | 0x8040, x87: before.x87 };
            up.restore();
            assert_ne!(FpEnv::save(), before);
        });
        let v = super::super::take_violations();
        assert_eq!(v.len(), 1, "{v:?}");
        assert!(v[0].contains("toward +∞") && v[0].contains("flush-to-zero") && v[0].contains("denormals-are-zero"), "{v:?}");
        assert_eq!(FpEnv::save(), before);
        assert!(guarded(|| 0) == 0 && super::super::take_violations().is_empty());
    }

    /// A timing loop's calls are checked once, after all of them: the change is still seen and
    /// undone, and the calls inside were not checked one by one.
    #[cfg(target_arch = "x86_64")]
    #[test]
    fn a_change_inside_a_timing_loop_is_seen_once_and_restored() {
        let before = ours();
        super::super::take_violations();
        checked_once(|| {
            for _ in 0..3 {
                guarded(|| FpEnv { mxcsr: (before.mxcsr & !0x6000) | 0x6000, x87: before.x87 }.restore());
            }
            // Not restored call by call: the guard was left to the loop's one check.
            assert_ne!(FpEnv::save().mxcsr & MXCSR_CONTROL, before.mxcsr & MXCSR_CONTROL);
            assert!(super::super::take_violations().is_empty());
        });
        let v = super::super::take_violations();
        assert!(v.len() == 1 && v[0].contains("toward zero"), "{v:?}");
        assert_eq!(FpEnv::save().mxcsr & MXCSR_CONTROL, before.mxcsr & MXCSR_CONTROL);
        // And after it, each call is checked again.
        guarded(|| FpEnv { mxcsr: before.mxcsr | 0x8000, x87: before.x87 }.restore());
        assert_eq!(super::super::take_violations().len(), 1);
        assert_eq!(FpEnv::save().mxcsr & MXCSR_CONTROL, before.mxcsr & MXCSR_CONTROL);
    }
}
