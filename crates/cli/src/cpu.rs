//! The instructions this binary was compiled to use, checked before anything else runs.
//!
//! On x86-64 the workspace builds for x86-64-v3 (`.cargo/config.toml`: AVX2, FMA, BMI1/2,
//! F16C, LZCNT, MOVBE on top of SSE4.2), with which the nonlinear integrators run 9–24 % faster
//! (bench/README.md, "Third pass"). A CPU without one of them would stop at the first such
//! instruction with SIGILL and no message. [`ensure_supported`] first reads the CPU's feature
//! bits (CPUID leaves 1, 7 and 0x8000_0001; OSXSAVE for the operating system's saving of the AVX
//! registers) and, if a feature the build enabled is missing, prints what to do and exits with
//! code 2.
//!
//! The check itself must run on any x86-64 CPU: it is integer work only (the masks are
//! constants of the build, from `cfg!(target_feature = …)`; `std`'s `is_x86_feature_detected!`
//! cannot be used, as it answers "yes" at compile time for every enabled feature), and the
//! message is written as bytes, with no formatting. `tests/cpu/check.sh` runs the binary on an
//! emulated Nehalem (no AVX) and Haswell (x86-64-v3) under qemu-user.

/// Prints the requirement and exits with code 2 if the CPU lacks an instruction-set extension
/// this build uses (module docs); returns otherwise.
#[inline(never)]
pub fn ensure_supported() {
    #[cfg(target_arch = "x86_64")]
    if !x86::supported() {
        use std::io::Write;
        let _ = std::io::stderr().write_all(x86::MESSAGE.as_bytes());
        std::process::exit(2);
    }
}

#[cfg(target_arch = "x86_64")]
mod x86 {
    use std::arch::x86_64::__cpuid_count;

    pub const MESSAGE: &str = "error: this dualspin was built for x86-64-v3 CPUs (AVX2, FMA, \
        BMI2: Intel since Haswell, AMD since Excavator), and this CPU or its operating system \
        lacks them.\nRebuild it for any x86-64 CPU with:\n    RUSTFLAGS=\"-C target-cpu=x86-64\" \
        cargo build --release\n";

    /// Bit `index` of a CPUID register if the build `enabled` its feature, else 0.
    const fn bit(enabled: bool, index: u32) -> u32 {
        if enabled { 1 << index } else { 0 }
    }

    /// CPUID leaf 1, ECX (Intel SDM vol. 2A, table 3-10).
    const LEAF1_ECX: u32 = bit(cfg!(target_feature = "sse3"), 0)
        | bit(cfg!(target_feature = "ssse3"), 9)
        | bit(cfg!(target_feature = "fma"), 12)
        | bit(cfg!(target_feature = "cmpxchg16b"), 13)
        | bit(cfg!(target_feature = "sse4.1"), 19)
        | bit(cfg!(target_feature = "sse4.2"), 20)
        | bit(cfg!(target_feature = "movbe"), 22)
        | bit(cfg!(target_feature = "popcnt"), 23)
        | bit(cfg!(target_feature = "xsave"), 26)
        | bit(cfg!(target_feature = "avx"), 28)
        | bit(cfg!(target_feature = "f16c"), 29);
    /// CPUID leaf 7 sub-leaf 0, EBX.
    const LEAF7_EBX: u32 = bit(cfg!(target_feature = "bmi1"), 3)
        | bit(cfg!(target_feature = "avx2"), 5)
        | bit(cfg!(target_feature = "bmi2"), 8);
    /// CPUID leaf 0x8000_0001, ECX (LAHF/SAHF, LZCNT).
    const EXT1_ECX: u32 =
        bit(cfg!(target_feature = "lahfsahf"), 0) | bit(cfg!(target_feature = "lzcnt"), 5);
    /// CPUID leaf 1 ECX bit 27: the OS has enabled XSAVE (CR4.OSXSAVE), with which it saves
    /// the AVX registers on a context switch.
    const OSXSAVE: u32 = 1 << 27;

    /// Whether every feature of the build is present (module docs).
    pub fn supported() -> bool {
        // CPUID exists on every x86-64 CPU; a leaf beyond the maximum would return another
        // leaf's bits, so each is read only if the maximum admits it (else zeros: "absent").
        let (max, max_ext) = (__cpuid_count(0, 0).eax, __cpuid_count(0x8000_0000, 0).eax);
        let leaf = |l: u32| __cpuid_count(l, 0);
        let l7_ebx = if max >= 7 { leaf(7).ebx } else { 0 };
        let e1_ecx = if max_ext >= 0x8000_0001 {
            leaf(0x8000_0001).ecx
        } else {
            0
        };
        has_all(leaf(1).ecx, l7_ebx, e1_ecx)
    }

    /// Whether the registers hold every bit of the masks and, for a build with AVX, the OS
    /// has enabled XSAVE (OSXSAVE), which it does to save the AVX registers.
    fn has_all(l1_ecx: u32, l7_ebx: u32, e1_ecx: u32) -> bool {
        l1_ecx & LEAF1_ECX == LEAF1_ECX
            && l7_ebx & LEAF7_EBX == LEAF7_EBX
            && e1_ecx & EXT1_ECX == EXT1_ECX
            && (!cfg!(target_feature = "avx") || l1_ecx & OSXSAVE != 0)
    }

    #[cfg(test)]
    mod tests {
        use super::*;

        #[test]
        fn a_missing_feature_or_os_support_fails_the_check() {
            // A CPU with every bit (and the OS saving SSE and AVX state) passes; one without
            // AVX2 (leaf 7 EBX bit 5), or whose OS does not save the YMM registers (XCR0 bit
            // 2), fails on a build that uses AVX2 (the x86-64-v3 build of .cargo/config.toml);
            // a baseline build (RUSTFLAGS="-C target-cpu=x86-64") asks for none of them.
            let all = u32::MAX;
            assert!(has_all(all, all, all));
            let v3 = cfg!(target_feature = "avx2");
            assert_eq!(has_all(all, all & !(1 << 5), all), !v3);
            assert_eq!(has_all(all & !OSXSAVE, all, all), !v3);
            assert_eq!(has_all(all & !(1 << 28), all, all), !v3);
            assert_eq!(has_all(all, all, all & !(1 << 5)), !v3);
            // Nehalem's leaf-1 ECX (SSE3 … POPCNT, no XSAVE/AVX) and no leaf-7 features.
            let nehalem = (1 << 0) | (1 << 9) | (1 << 13) | (1 << 19) | (1 << 20) | (1 << 23);
            assert_eq!(has_all(nehalem, 0, 1), !v3);
            // The machine running the tests runs this build, so it passes.
            assert!(supported());
        }
    }
}
