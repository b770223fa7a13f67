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

/// Run `f` (a plugin call) with the environment saved before and restored after; the
/// change it made, if any, is recorded as a violation of this thread's current call.
pub fn guarded<T>(f: impl FnOnce() -> T) -> T {
    let before = FpEnv::save();
    let out = f();
    let after = FpEnv::save();
    if let Some(why) = after.changed_from(before) {
        before.restore();
        super::violation(why);
    }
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
}
