//! The small built-in campaign that `syncfmu reproduce` runs beside its own runs: a child process, its
//! output collected as it comes, interrupted if reproduce stops at an error.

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
    let child = std::process::Command::new(&python)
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
/// workers and their `syncfmu batch` processes with it), killing it after [`CAMPAIGN_GRACE`]: no campaign
/// goes on writing into DIR after reproduce has exited.
pub(super) struct CampaignRun {
    pid: u32,
    output: Option<std::thread::JoinHandle<std::io::Result<std::process::Output>>>,
}

impl Drop for CampaignRun {
    fn drop(&mut self) {
        let Some(thread) = self.output.take() else { return };
        let signal = |signal| {
            // SAFETY: kill(2) takes no pointers. While the thread runs, the child is not reaped (but for the
            // instant between its reaping and the thread's end), so the pid is still the campaign's.
            if !thread.is_finished() {
                unsafe { libc::kill(self.pid as libc::pid_t, signal) };
            }
        };
        signal(libc::SIGINT);
        let interrupted = std::time::Instant::now();
        while !thread.is_finished() && interrupted.elapsed() < CAMPAIGN_GRACE {
            std::thread::sleep(std::time::Duration::from_millis(50));
        }
        signal(libc::SIGKILL);
        // Its pipes close with it: the thread ends.
        let _ = thread.join();
    }
}

/// How long an interrupted campaign may take to close its cluster before it is killed.
const CAMPAIGN_GRACE: std::time::Duration = std::time::Duration::from_secs(15);

/// The started campaign's summary line, or why it failed (its stderr).
pub(super) fn finish_campaign(mut run: CampaignRun) -> std::result::Result<String, String> {
    let done = run
        .output
        .take()
        .expect("a started campaign's thread")
        .join()
        .map_err(|_| "the thread waiting for python -m syncfmu.campaign panicked".to_string())?
        .map_err(|e| format!("waiting for python -m syncfmu.campaign: {e}"))?;
    let stdout = String::from_utf8_lossy(&done.stdout);
    if !done.status.success() {
        return Err(format!(
            "python -m syncfmu.campaign reproduce failed: {}",
            String::from_utf8_lossy(&done.stderr).trim()
        ));
    }
    Ok(stdout.lines().find(|l| l.contains("cases")).unwrap_or("").to_string())
}
