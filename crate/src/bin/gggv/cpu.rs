//! CPU time of the whole process (user + system, all threads).

/// Seconds of CPU time this process has used so far.
#[cfg(unix)]
pub fn process_seconds() -> f64 {
    // SAFETY: getrusage only writes into the struct we pass.
    let mut usage: libc::rusage = unsafe { std::mem::zeroed() };
    let rc = unsafe { libc::getrusage(libc::RUSAGE_SELF, &mut usage) };
    if rc != 0 {
        return f64::NAN;
    }
    let secs = |t: libc::timeval| t.tv_sec as f64 + t.tv_usec as f64 * 1e-6;
    secs(usage.ru_utime) + secs(usage.ru_stime)
}

/// Seconds of CPU time this process has used so far (not measured on this platform).
#[cfg(not(unix))]
pub fn process_seconds() -> f64 {
    f64::NAN
}
