//! Issue 24, items 1 to 3: what a C importer can do from several threads at once, through the C
//! functions (docs/reliability.md, "The C boundary"). FMI lets instances live on different threads and
//! FMU states move between instances of one FMU; it forbids two calls on one instance at once and calls
//! after fmi2FreeInstance, and these tests make such calls anyway. Without the sanitizer most of the
//! faults they provoke are silent (a read of freed memory, two `&mut` to one instance): the suite runs
//! them under AddressSanitizer too (tools/scripts/sanitize.sh), where each one is a report.

mod toy;

use fmu_runtime::fmi2 as ffi;
use fmu_runtime::fmi2::fmi2Status::{self, *};
use fmu_runtime::fmi2::{fmi2Byte, fmi2Component, fmi2FMUstate};
use fmu_runtime::{variables, Model, ModelInfo, StepFailure, Values, Variable};
use fmu_testing::Harness;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering::SeqCst};
use std::sync::{mpsc, Arc, Barrier, Mutex, MutexGuard};
use std::thread;
use std::time::{Duration, Instant};
use toy::{vr, Toy, Var};

/// One test at a time: the double free must not meet another test's instance at the freed address, and
/// the racing tests want both cores.
fn serial() -> MutexGuard<'static, ()> {
    static SERIAL: Mutex<()> = Mutex::new(());
    SERIAL.lock().unwrap_or_else(|poisoned| poisoned.into_inner())
}

fn ready() -> Harness<Toy> {
    let h = Harness::<Toy>::new("toy");
    h.initialize();
    h
}

/// A small deterministic generator (xorshift64*), so that a failing run can be repeated.
struct Rng(u64);

impl Rng {
    fn below(&mut self, n: usize) -> usize {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 33) as usize % n
    }
}

// ----------------------------------------------------------------------------------------------------
// Item 2: one instance, two threads

variables! {
    pub enum PVar {
        U => Variable::real("u").input(1.0),
        Y => Variable::real("y").output(&[PVar::U], &[PVar::U]),
    }
}

/// Counts how many of its partial derivatives run at once: more than one means two calls were inside
/// one instance together. Used by one test only (the counters are the process's).
struct Probe;

static INSIDE: AtomicUsize = AtomicUsize::new(0);
static OVERLAPS: AtomicUsize = AtomicUsize::new(0);

impl Model for Probe {
    type Var = PVar;
    const INFO: ModelInfo = ModelInfo { identifier: "Probe", ..Toy::INFO };
    const PROVIDES_DIRECTIONAL_DERIVATIVE: bool = true;

    fn evaluate(v: &mut Values<PVar>, _t: f64) {
        v.set_real(PVar::Y, v.real(PVar::U));
    }
    fn do_step(_v: &mut Values<PVar>, _t: f64, _h: f64) -> Result<(), StepFailure> {
        Ok(())
    }
    fn partial_derivative(_v: &Values<PVar>, unknown: PVar, known: PVar) -> Option<f64> {
        if INSIDE.fetch_add(1, SeqCst) != 0 {
            OVERLAPS.fetch_add(1, SeqCst);
        }
        // Long enough that the other thread's call arrives while this one runs.
        for _ in 0..200 {
            std::hint::spin_loop();
        }
        INSIDE.fetch_sub(1, SeqCst);
        (unknown == PVar::Y && known == PVar::U).then_some(1.0)
    }
}

/// Keeps the calling thread on one CPU: a loaded machine's scheduler otherwise tends to stack the two
/// threads of the test below on one core, where they take turns and never meet.
#[cfg(target_os = "linux")]
fn pin_to_cpu(cpu: usize) {
    extern "C" {
        fn sched_setaffinity(pid: i32, size: usize, mask: *const u64) -> i32;
    }
    let cpus = thread::available_parallelism().map_or(1, |n| n.get());
    let mask: u64 = 1 << (cpu % cpus.min(64));
    // SAFETY: pid 0 is the calling thread; the mask is 8 valid bytes. A failure leaves the thread unpinned.
    unsafe { sched_setaffinity(0, std::mem::size_of::<u64>(), &mask) };
}

#[cfg(windows)]
fn pin_to_cpu(cpu: usize) {
    extern "system" {
        fn GetCurrentThread() -> *mut std::ffi::c_void;
        fn SetThreadAffinityMask(thread: *mut std::ffi::c_void, mask: usize) -> usize;
    }
    let cpus = thread::available_parallelism().map_or(1, |n| n.get());
    // SAFETY: the pseudo-handle of the calling thread; a failure leaves the thread unpinned.
    unsafe { SetThreadAffinityMask(GetCurrentThread(), 1 << (cpu % cpus.min(usize::BITS as usize))) };
}

#[cfg(not(any(target_os = "linux", windows)))]
fn pin_to_cpu(_cpu: usize) {}

/// Both threads wait here for round `r`, then start their calls at once.
fn rendezvous(arrived: &AtomicUsize, r: usize) {
    arrived.fetch_add(1, SeqCst);
    let mut spins = 0u32;
    while arrived.load(SeqCst) < 2 * (r + 1) {
        spins += 1;
        if spins > 1000 {
            thread::yield_now();
        } else {
            std::hint::spin_loop();
        }
    }
}

/// Item 2: the guard was a load and then a store, so two threads calling at the same moment both got in
/// (each with a `&mut` to the instance). Rounds of two simultaneous fmi2GetDirectionalDerivative calls:
/// never two inside at once, and the loser is refused with a message naming both calls.
#[test]
fn two_calls_on_one_instance_never_run_together() {
    let _serial = serial();
    const MET: usize = 20_000;
    let h = Harness::<Probe>::new("probe");
    h.initialize();
    let c = h.component() as usize;
    let arrived = Arc::new(AtomicUsize::new(0));
    let stop = Arc::new(AtomicBool::new(false));
    // Rounds in which the two calls met (one was refused): the threads of a loaded machine often do not
    // run at the same time, so the test goes on until enough of them did.
    let met = Arc::new(AtomicUsize::new(0));
    let deadline = Instant::now() + Duration::from_secs(30);
    let threads: Vec<_> = (0..2)
        .map(|k| {
            let (arrived, stop, met) = (arrived.clone(), stop.clone(), met.clone());
            thread::spawn(move || {
                pin_to_cpu(k);
                // Nothing here panics: a panic would leave the other thread waiting at the rendezvous.
                let (mut ok, mut refused, mut wrong) = (0usize, 0usize, vec![]);
                for r in 0.. {
                    if k == 0 && (met.load(SeqCst) >= MET || Instant::now() > deadline) {
                        stop.store(true, SeqCst);
                    }
                    rendezvous(&arrived, r);
                    if stop.load(SeqCst) {
                        break;
                    }
                    // The thread that arrived last sets off at once, the other one a cache miss later:
                    // a delay swept over the rounds lines the two calls up exactly in some of them.
                    if k == 1 {
                        for i in 0..r % 512 {
                            std::hint::black_box(i);
                        }
                    }
                    let mut dv = [f64::NAN];
                    let status = unsafe {
                        ffi::get_directional_derivative::<Probe>(
                            c as fmi2Component,
                            &(PVar::Y as u32),
                            1,
                            &(PVar::U as u32),
                            1,
                            &2.0,
                            dv.as_mut_ptr(),
                        )
                    };
                    match status {
                        fmi2OK if dv[0] == 2.0 => ok += 1,
                        fmi2Error => {
                            refused += 1;
                            met.fetch_add(1, SeqCst);
                        }
                        other => wrong.push(format!("round {r}: {other:?}, {dv:?}")),
                    }
                }
                (ok, refused, wrong)
            })
        })
        .collect();
    let results: Vec<_> = threads.into_iter().map(|t| t.join().unwrap()).collect();
    let (ok, refused): (usize, usize) = results.iter().fold((0, 0), |(a, b), r| (a + r.0, b + r.1));
    let log = h.take_log();
    let overlaps = OVERLAPS.load(SeqCst);
    assert_eq!(overlaps, 0, "two calls ran inside one instance at once ({ok} OK, {refused} refused)");
    let wrong: Vec<_> = results.iter().flat_map(|r| &r.2).collect();
    assert!(wrong.is_empty(), "{wrong:?}");
    assert!(refused >= MET / 10 && ok > 0, "the threads seldom met: {ok} OK, {refused} refused");
    assert_eq!(log.len(), refused, "one message per refusal");
    let expected = "fmi2GetDirectionalDerivative: refused while fmi2GetDirectionalDerivative is running";
    assert!(log.iter().all(|l| l.status == fmi2Error && l.message.starts_with(expected)), "{:?}", log.first());
}

// ----------------------------------------------------------------------------------------------------
// Item 1: FMU states used by several instances on several threads

unsafe fn overwrite_state(c: fmi2Component, state: usize) -> fmi2Status {
    let mut raw = state as fmi2FMUstate;
    let status = unsafe { ffi::get_fmu_state::<Toy>(c, &mut raw) };
    assert_eq!(raw as usize, state, "an overwrite keeps the handle");
    status
}

unsafe fn serialize(c: fmi2Component, state: usize) -> Result<Vec<u8>, fmi2Status> {
    let mut size = 0;
    let status = unsafe { ffi::serialized_fmu_state_size::<Toy>(c, state as fmi2FMUstate, &mut size) };
    if status != fmi2OK {
        return Err(status);
    }
    let mut bytes = vec![0u8; size];
    let status =
        unsafe { ffi::serialize_fmu_state::<Toy>(c, state as fmi2FMUstate, bytes.as_mut_ptr() as *mut fmi2Byte, size) };
    if status != fmi2OK {
        return Err(status);
    }
    Ok(bytes)
}

unsafe fn deserialize(c: fmi2Component, bytes: &[u8], into: usize) -> (fmi2Status, usize) {
    let mut raw = into as fmi2FMUstate;
    let status =
        unsafe { ffi::deserialize_fmu_state::<Toy>(c, bytes.as_ptr() as *const fmi2Byte, bytes.len(), &mut raw) };
    (status, raw as usize)
}

unsafe fn free_state(c: fmi2Component, state: usize) -> fmi2Status {
    let mut raw = state as fmi2FMUstate;
    unsafe { ffi::free_fmu_state::<Toy>(c, &mut raw) }
}

/// The instance's own step from wherever its time is now.
fn step_on(h: &Harness<Toy>) {
    let (status, t) = h.last_successful_time();
    assert_eq!(status, fmi2OK);
    assert_eq!(h.step(t, 0.01), fmi2OK, "{:?}", h.take_log());
}

/// Item 1: the registry's lock was let go before the snapshot was used, so one thread overwrote or freed
/// a state while another read it (a heap use after free under the sanitizer) and two threads restoring one
/// state held two `&mut` to it. Four threads with an instance each share six states made by two other
/// instances: they overwrite, serialize, deserialize into, restore, free and remake them at random, and
/// pass states of their own to the next thread. Every call answers OK, or refuses a state another thread
/// has just freed; every blob read back is whole.
#[test]
fn fmu_states_are_shared_safely_across_threads() {
    let _serial = serial();
    const THREADS: usize = 4;
    const SHARED: usize = 6;
    const OPS: usize = 4000;
    let makers = [ready(), ready()];
    let shared: Arc<Vec<AtomicUsize>> = Arc::new(
        (0..SHARED)
            .map(|k| AtomicUsize::new(Harness::<Toy>::raw_state(makers[k % 2].get_state().1) as usize))
            .collect(),
    );
    let maker = makers[0].component() as usize;
    let done = Arc::new(Barrier::new(THREADS));
    let (senders, receivers): (Vec<_>, Vec<_>) = (0..THREADS).map(|_| mpsc::channel::<usize>()).unzip();
    let mut receivers: Vec<_> = receivers.into_iter().map(Some).collect();
    let threads: Vec<_> = (0..THREADS)
        .map(|k| {
            let (shared, done) = (shared.clone(), done.clone());
            let next = senders[(k + 1) % THREADS].clone();
            let inbox = receivers[k].take().unwrap();
            let h = ready();
            h.set_real(&[vr(Var::Rate)], &[k as f64 + 1.0]);
            thread::spawn(move || {
                let c = h.component();
                let mut rng = Rng(0x9e37_79b9_7f4a_7c15 ^ k as u64);
                let freed = |status: fmi2Status, h: &Harness<Toy>, what: &str| {
                    let log = h.take_log();
                    assert_eq!(status, fmi2Error, "{what}: {log:?}");
                    assert!(log.iter().any(|l| l.message.contains("or was freed")), "{what}: {log:?}");
                };
                let mut blob = None;
                for _ in 0..OPS {
                    let slot = &shared[rng.below(SHARED)];
                    let state = slot.load(SeqCst);
                    unsafe {
                        match rng.below(7) {
                            0 => match overwrite_state(c, state) {
                                fmi2OK => {}
                                status => freed(status, &h, "overwrite"),
                            },
                            1 => match serialize(c, state) {
                                Ok(bytes) => {
                                    let (status, copy) = deserialize(c, &bytes, 0);
                                    assert_eq!(status, fmi2OK, "a torn blob: {:?}", h.take_log());
                                    assert_eq!(free_state(c, copy), fmi2OK);
                                    blob = Some(bytes);
                                }
                                Err(status) => freed(status, &h, "serialize"),
                            },
                            2 => match deserialize(c, blob.as_deref().unwrap_or(&[]), state) {
                                (fmi2OK, _) => {}
                                (status, _) if blob.is_none() => assert_eq!(status, fmi2Error),
                                (status, _) => freed(status, &h, "deserialize into"),
                            },
                            3 => match ffi::set_fmu_state::<Toy>(c, state as fmi2FMUstate) {
                                fmi2OK => step_on(&h),
                                status => freed(status, &h, "restore"),
                            },
                            4 => {
                                // Free a shared state and put a new one in its place.
                                let (status, fresh) = h.get_state();
                                assert_eq!(status, fmi2OK);
                                let old = slot.swap(Harness::<Toy>::raw_state(fresh) as usize, SeqCst);
                                match free_state(c, old) {
                                    fmi2OK => {}
                                    status => freed(status, &h, "free"),
                                }
                            }
                            5 => {
                                let (status, mine) = h.get_state();
                                assert_eq!(status, fmi2OK);
                                next.send(Harness::<Toy>::raw_state(mine) as usize).unwrap();
                            }
                            _ => {
                                if let Ok(theirs) = inbox.try_recv() {
                                    assert_eq!(ffi::set_fmu_state::<Toy>(c, theirs as fmi2FMUstate), fmi2OK);
                                    step_on(&h);
                                    assert!(serialize(c, theirs).is_ok());
                                    assert_eq!(free_state(c, theirs), fmi2OK);
                                }
                            }
                        }
                    }
                }
                // Every thread has sent all it will send: take in the rest.
                done.wait();
                for theirs in inbox.try_iter() {
                    assert_eq!(unsafe { free_state(c, theirs) }, fmi2OK);
                }
                h
            })
        })
        .collect();
    drop(senders);
    let harnesses: Vec<Harness<Toy>> = threads.into_iter().map(|t| t.join().unwrap()).collect();
    for slot in shared.iter() {
        let _ = unsafe { free_state(maker as fmi2Component, slot.load(SeqCst)) };
    }
    drop(harnesses);
}

// ----------------------------------------------------------------------------------------------------
// Item 3: fmi2FreeInstance

/// A second fmi2FreeInstance of one instance freed it twice (glibc aborts, the sanitizer reports a double
/// free); now it is recognised as not live and changes nothing.
#[test]
fn a_second_free_instance_is_harmless() {
    let _serial = serial();
    let mut h = ready();
    let c = h.component();
    h.free_instance();
    ffi::free_instance::<Toy>(c);
    // A NULL component is no instance either.
    ffi::free_instance::<Toy>(std::ptr::null_mut());
    let log = h.take_log();
    assert!(log.is_empty(), "{log:?}");
}

/// A call held open by its logger callback: the hook below blocks the thread named "holder" on its first
/// message until the test lets it go, and every other thread named in `lingering` for a moment.
struct Held {
    inside: Barrier,
    release: Barrier,
    refusals: AtomicUsize,
}

fn hold_calls(h: &Harness<Toy>, linger: Duration) -> Arc<Held> {
    let held = Arc::new(Held { inside: Barrier::new(2), release: Barrier::new(2), refusals: AtomicUsize::new(0) });
    let hook = held.clone();
    h.on_log(move |_, line| match thread::current().name() {
        Some("holder") if line.message.contains("rate = 11.0") => {
            hook.inside.wait();
            hook.release.wait();
        }
        Some(name) if name.starts_with("refused") && line.message.contains("refused while") => {
            hook.refusals.fetch_add(1, SeqCst);
            // Still inside the refused call when the instance is freed.
            thread::sleep(linger);
        }
        _ => {}
    });
    held
}

/// A thread whose fmi2SetReal is refused (rate out of range) and logged, and held there.
fn spawn_holder(c: usize) -> thread::JoinHandle<fmi2Status> {
    thread::Builder::new()
        .name("holder".into())
        .spawn(move || unsafe { ffi::set_real::<Toy>(c as fmi2Component, &vr(Var::Rate), 1, &11.0) })
        .unwrap()
}

/// fmi2FreeInstance while another thread's call runs is refused and logged; the instance lives on.
#[test]
fn free_instance_during_a_call_on_another_thread_is_refused() {
    let _serial = serial();
    let h = ready();
    let c = h.component() as usize;
    let held = hold_calls(&h, Duration::ZERO);
    let holder = spawn_holder(c);
    held.inside.wait();
    ffi::free_instance::<Toy>(c as fmi2Component);
    held.release.wait();
    assert_eq!(holder.join().unwrap(), fmi2Error);
    let log = h.take_log();
    assert!(
        log.iter().any(|l| l.message.starts_with("fmi2FreeInstance: refused while fmi2SetReal is running")),
        "{log:?}"
    );
    assert_eq!(h.step(0.0, 0.1), fmi2OK, "the instance is still there");
}

/// Frees an instance while `refusers` calls refused on other threads are still logging their refusal
/// (each lingers in the logger for `linger`); the held call ends first, as the free requires.
fn free_under_refused_calls(refusers: usize, linger: Duration) {
    let mut h = ready();
    let c = h.component() as usize;
    let held = hold_calls(&h, linger);
    let holder = spawn_holder(c);
    held.inside.wait();
    let refused: Vec<_> = (0..refusers)
        .map(|k| {
            thread::Builder::new()
                .name(format!("refused-{k}"))
                .spawn(move || unsafe {
                    let mut x = f64::NAN;
                    ffi::get_real::<Toy>(c as fmi2Component, &vr(Var::X), 1, &mut x)
                })
                .unwrap()
        })
        .collect();
    // Each refused call has started (it is logging its refusal) before the held one ends.
    let waiting = Instant::now();
    while held.refusals.load(SeqCst) < refusers {
        let n = held.refusals.load(SeqCst);
        assert!(waiting.elapsed() < Duration::from_secs(20), "{n} of {refusers} refused calls were logged");
        thread::yield_now();
    }
    held.release.wait();
    assert_eq!(holder.join().unwrap(), fmi2Error);
    h.free_instance();
    for t in refused {
        assert_eq!(t.join().unwrap(), fmi2Error);
    }
    let log = h.take_log();
    let refusals = log.iter().filter(|l| l.message.starts_with("fmi2GetReal: refused while fmi2SetReal")).count();
    assert_eq!(refusals, refusers, "{log:?}");
}

/// Item 3's second half: a call refused because another one runs logged its refusal through the slot,
/// which the owner could free meanwhile (the running call ends, the instance is freed): the refused call
/// then wrote to freed memory (the sanitizer's heap-use-after-free).
#[test]
fn a_refused_call_outlives_the_free_of_its_instance() {
    let _serial = serial();
    free_under_refused_calls(1, Duration::from_millis(20));
}

/// The same on many instances and threads at once: four groups, twelve instances each, three refused
/// calls lingering a different time under each free. Each refusal is logged, not only the first of
/// those that overlap (the guard against an endless logger recursion is per thread).
#[test]
fn refused_calls_on_many_threads_outlive_frees() {
    let _serial = serial();
    let groups: Vec<_> = (0..4u64)
        .map(|g| {
            thread::spawn(move || {
                for round in 0..12u64 {
                    free_under_refused_calls(3, Duration::from_micros((g * 7 + round * 13) % 40 * 50));
                }
            })
        })
        .collect();
    for g in groups {
        g.join().unwrap();
    }
}
