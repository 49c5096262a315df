//! The small built-in campaign that `syncfmu reproduce` runs beside its own runs: a child process, its
//! output collected as it comes, interrupted if reproduce stops at an error.

use std::os::unix::process::CommandExt;
use syncfmu::models;

/// The small built-in campaign on Dask (syncfmu.campaign, docs/campaign.md) with this run's FMUs and this
/// binary, started as a child process as soon as the FMUs are packaged: it then runs beside the Rust
/// master's runs, which use one core. A thread collects its output as it comes (a full pipe would stall
/// it); [`finish_campaign`] waits for it. Its page is DIR/campaign/report.html.
pub(super) fn start_campaign(out: &std::path::Path) -> std::result::Result<CampaignRun, String> {
    let root = models::workspace_root();
    let python = root.join(".venv/bin/python");
    if !python.exists() {
        return Err(format!("{} is missing: run tools/scripts/setup.sh", python.display()));
    }
    let exe = std::env::current_exe().map_err(|e| format!("the syncfmu binary's path: {e}"))?;
    adopt_orphans();
    let mut command = std::process::Command::new(&python);
    // Its stop is SIGINT (Ctrl-C: the campaign closes its cluster), which a process started with SIGINT
    // ignored would ignore too, and so would Python: a shell starts background jobs so (`... &`, nohup), and
    // a campaign started from such a reproduce ran on until it was killed, leaving its workers behind.
    // SAFETY: between fork and exec the closure calls only signal(2), which is async-signal-safe.
    unsafe {
        command.pre_exec(|| {
            libc::signal(libc::SIGINT, libc::SIG_DFL);
            Ok(())
        });
    }
    let child = command
        .args(["-m", "syncfmu.campaign", "reproduce", "--quiet", "--out"])
        .arg(out.join("campaign"))
        .arg("--fmus")
        .arg(out.join("fmus"))
        .arg("--syncfmu")
        .arg(exe)
        .stdin(std::process::Stdio::null())
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .map_err(|e| format!("starting {}: {e}", python.display()))?;
    let pid = child.id();
    Ok(CampaignRun { pid, output: Some(std::thread::spawn(move || child.wait_with_output())) })
}

/// The campaign's process and the thread collecting its output. Dropped unfinished (reproduce stopped at
/// an error), it interrupts the campaign as Ctrl-C would and waits for it to close its Dask cluster (its
/// workers and their `syncfmu batch` processes with it), killing it after [`CAMPAIGN_GRACE`], and then
/// whatever it left ([`end_orphans`]): no campaign goes on writing into DIR after reproduce has exited.
pub(super) struct CampaignRun {
    pid: u32,
    output: Option<std::thread::JoinHandle<std::io::Result<std::process::Output>>>,
}

impl Drop for CampaignRun {
    fn drop(&mut self) {
        let Some(thread) = self.output.take() else { return };
        // While the thread runs, the child is not reaped, so the pid is still the campaign's (a zombie once
        // it has exited, until the thread has read its pipes to the end and waited for it).
        let dead = || thread.is_finished() || exited(self.pid);
        let signal = |signal| {
            if !thread.is_finished() {
                // SAFETY: kill(2) takes no pointers; the pid is the campaign's (above).
                unsafe { libc::kill(self.pid as libc::pid_t, signal) };
            }
        };
        signal(libc::SIGINT);
        wait_until(CAMPAIGN_GRACE, dead);
        let killed = !dead();
        if killed {
            signal(libc::SIGKILL);
            wait_until(std::time::Duration::from_secs(5), dead);
        }
        // Its workers, had it no time to stop them, are this process's children now: ended before the thread
        // is joined, as they may hold the pipes it reads.
        let orphans = end_orphans(self.pid);
        if killed {
            let left = match orphans {
                0 => String::new(),
                1 => ", and the process it left".to_string(),
                n => format!(", and the {n} processes it left"),
            };
            eprintln!(
                "warning: the small campaign did not stop within {} s of its interrupt: killed{left}",
                CAMPAIGN_GRACE.as_secs()
            );
        }
        let _ = thread.join();
    }
}

/// How long an interrupted campaign may take to close its cluster before it is killed.
const CAMPAIGN_GRACE: std::time::Duration = std::time::Duration::from_secs(15);

/// How long the processes a finished or killed campaign left may take to exit before they are killed.
const ORPHAN_GRACE: std::time::Duration = std::time::Duration::from_secs(5);

/// Makes this process the reaper of its orphaned descendants (Linux's PR_SET_CHILD_SUBREAPER): when the
/// campaign's process dies before its Dask workers (killed, or under load slower to close its cluster than
/// it was given), they and their `syncfmu batch` processes are reparented here instead of to init, where
/// [`end_orphans`] finds them. Seen once in the suite under load: two such processes outlived reproduce.
fn adopt_orphans() {
    // SAFETY: prctl(2) with integer arguments only.
    unsafe { libc::prctl(libc::PR_SET_CHILD_SUBREAPER, 1 as libc::c_ulong, 0, 0, 0) };
}

/// Whether the process has exited: gone, or a zombie not yet reaped.
fn exited(pid: u32) -> bool {
    std::fs::read_to_string(format!("/proc/{pid}/stat"))
        .map_or(true, |stat| stat.rsplit_once(')').and_then(|(_, rest)| rest.split_whitespace().next()) == Some("Z"))
}

/// This process's children (from /proc: every process whose parent it is), but `except`.
fn children(except: u32) -> Vec<libc::pid_t> {
    let me = std::process::id();
    let parent = |pid: u32| -> Option<u32> {
        let stat = std::fs::read_to_string(format!("/proc/{pid}/stat")).ok()?;
        stat.rsplit_once(')')?.1.split_whitespace().nth(1)?.parse().ok()
    };
    let Ok(dir) = std::fs::read_dir("/proc") else { return vec![] };
    dir.filter_map(|entry| entry.ok()?.file_name().to_str()?.parse::<u32>().ok())
        .filter(|&pid| pid != except && parent(pid) == Some(me))
        .filter_map(|pid| libc::pid_t::try_from(pid).ok())
        .collect()
}

/// Polls `done` every 50 ms for up to `limit`.
fn wait_until(limit: std::time::Duration, done: impl Fn() -> bool) {
    let start = std::time::Instant::now();
    while !done() && start.elapsed() < limit {
        std::thread::sleep(std::time::Duration::from_millis(50));
    }
}

/// Reaps the processes the campaign `campaign` left behind (this process's children but the campaign's own,
/// which its thread reaps), giving them [`ORPHAN_GRACE`] to exit on their own and killing them after it.
/// Each killed one's children become this process's in turn, and are found on the next pass. Returns how
/// many it found.
fn end_orphans(campaign: u32) -> usize {
    let start = std::time::Instant::now();
    let mut seen = std::collections::HashSet::new();
    loop {
        let alive: Vec<libc::pid_t> = children(campaign)
            .into_iter()
            .filter(|&pid| {
                let mut status = 0;
                // SAFETY: waitpid(2) on a child of this process, writing only `status`.
                unsafe { libc::waitpid(pid, &mut status, libc::WNOHANG) == 0 }
            })
            .collect();
        seen.extend(alive.iter().copied());
        if alive.is_empty() || start.elapsed() > ORPHAN_GRACE * 3 {
            return seen.len();
        }
        if start.elapsed() >= ORPHAN_GRACE {
            for &pid in &alive {
                // SAFETY: kill(2) of a child of this process not yet reaped (so its pid is not reused).
                unsafe { libc::kill(pid, libc::SIGKILL) };
            }
        }
        std::thread::sleep(std::time::Duration::from_millis(50));
    }
}

/// The started campaign's summary line, or why it failed (its stderr).
pub(super) fn finish_campaign(mut run: CampaignRun) -> std::result::Result<String, String> {
    let done = run
        .output
        .take()
        .expect("a started campaign's thread")
        .join()
        .map_err(|_| "the thread waiting for python -m syncfmu.campaign panicked".to_string())?
        .map_err(|e| format!("waiting for python -m syncfmu.campaign: {e}"))?;
    end_orphans(run.pid);
    let stdout = String::from_utf8_lossy(&done.stdout);
    if !done.status.success() {
        return Err(format!(
            "python -m syncfmu.campaign reproduce failed: {}",
            String::from_utf8_lossy(&done.stderr).trim()
        ));
    }
    Ok(stdout.lines().find(|l| l.contains("cases")).unwrap_or("").to_string())
}
