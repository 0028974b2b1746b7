//! The memory a run's log may take: checked up front against what the machine has, so a
//! log that an overcommitting allocator would accept is refused before the run instead
//! of being killed by the kernel later.

/// Bytes the machine can still give without paging out other work: `MemAvailable` plus
/// `SwapFree` from `/proc/meminfo` (Linux), or `None` where that is not known (then only
/// the allocation itself is checked).
pub fn available_bytes() -> Option<f64> {
    let text = std::fs::read_to_string("/proc/meminfo").ok()?;
    let field = |name: &str| -> Option<f64> {
        let line = text.lines().find(|l| l.starts_with(name))?;
        let kb: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
        Some(kb * 1024.0)
    };
    let available = field("MemAvailable:")?;
    Some(available + field("SwapFree:").unwrap_or(0.0))
}
