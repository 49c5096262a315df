//! FMU states (fmi2GetFMUstate & co.): what one holds, how an instance is restored from it, and their
//! serialized form, which is untrusted input (an importer may hand back any bytes). The handles the
//! importer holds are ffi/handles.rs's.
//!
//! Byte format, version 2, little-endian, never a raw memory copy:
//!
//! | field | bytes |
//! |---|---|
//! | magic `SYNCFMU` + NUL | 8 |
//! | format version (u32) | 4 |
//! | GUID length (u32), GUID (UTF-8) | 4 + n |
//! | state code (u8), terminated (u8), stop time defined (u8) | 3 |
//! | time, start time, stop time (f64) | 24 |
//! | number of values (u32), values (f64 each, value-reference order) | 4 + 8 m |
//! | number of input derivatives (u32), input derivatives (f64 each: per declared input, orders 1..max) | 4 + 8 d |
//! | CRC-32 of everything before it (u32) | 4 |
//!
//! A blob from another model, another table (GUID), a truncated or corrupted one is refused; so is one
//! whose content the FMU could not have reached through its setters (see `Snapshot::check_content`).

use super::instance::Instance;
use super::log::Sink;
use super::state::State;
use super::status::{error, Notice};
use super::time::{check_experiment, check_time, is_past_stop};
use crate::model::{InputDerivatives, Model, Values, VariableSet};

const MAGIC: &[u8; 8] = b"SYNCFMU\0";
/// 2: the input derivatives set for the next step were added (version 1 had none).
const FORMAT_VERSION: u32 = 2;

/// An FMU state in memory, handed to the importer behind a handle (ffi/handles.rs).
pub struct Snapshot<M: Model> {
    pub(crate) guid: String,
    pub(crate) state: State,
    pub(crate) terminated: bool,
    pub(crate) time: f64,
    pub(crate) start_time: f64,
    pub(crate) stop_time: Option<f64>,
    pub(crate) values: Values<M::Var>,
    pub(crate) input_derivatives: InputDerivatives<M::Var>,
}

impl<M: Model> Snapshot<M> {
    pub fn of<S: Sink>(instance: &Instance<M, S>) -> Self {
        Snapshot {
            guid: instance.guid.clone(),
            state: instance.state,
            terminated: instance.terminated,
            time: instance.time,
            start_time: instance.start_time,
            stop_time: instance.stop_time,
            values: instance.values.clone(),
            input_derivatives: instance.input_derivatives.clone(),
        }
    }

    /// Puts the instance in this state. The caller has checked that the instance's interface can be in it.
    pub fn restore_into<S: Sink>(&self, instance: &mut Instance<M, S>) {
        instance.state = self.state;
        instance.time = self.time;
        instance.start_time = self.start_time;
        instance.stop_time = self.stop_time;
        instance.terminated = self.terminated;
        instance.values.copy_from(&self.values);
        instance.input_derivatives.clone_from(&self.input_derivatives);
        instance.dirty = true;
    }

    pub fn serialize(&self) -> Vec<u8> {
        let mut b = Vec::with_capacity(self.serialized_size());
        b.extend_from_slice(MAGIC);
        b.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
        b.extend_from_slice(&(self.guid.len() as u32).to_le_bytes());
        b.extend_from_slice(self.guid.as_bytes());
        b.extend_from_slice(&[self.state as u8, self.terminated as u8, self.stop_time.is_some() as u8]);
        for x in [self.time, self.start_time, self.stop_time.unwrap_or(0.0)] {
            b.extend_from_slice(&x.to_le_bytes());
        }
        let values = self.values.as_slice();
        b.extend_from_slice(&(values.len() as u32).to_le_bytes());
        for x in values {
            b.extend_from_slice(&x.to_le_bytes());
        }
        let derivatives = self.input_derivatives.as_slice();
        b.extend_from_slice(&(derivatives.len() as u32).to_le_bytes());
        for x in derivatives {
            b.extend_from_slice(&x.to_le_bytes());
        }
        let crc = crc32fast::hash(&b);
        b.extend_from_slice(&crc.to_le_bytes());
        b
    }

    pub fn serialized_size(&self) -> usize {
        let (values, derivatives) = (self.values.as_slice().len(), self.input_derivatives.as_slice().len());
        8 + 4 + 4 + self.guid.len() + 3 + 24 + 4 + 8 * values + 4 + 8 * derivatives + 4
    }

    /// Reads a blob written by [`Snapshot::serialize`] for a model with this GUID.
    pub fn deserialize(bytes: &[u8], guid: &str) -> Result<Self, Notice> {
        let corrupt = |what: &str| error(format!("serialized FMU state refused: {what}"));
        if bytes.len() < 4 + MAGIC.len() + 4 {
            return Err(corrupt(&format!("{} bytes is too short", bytes.len())));
        }
        let (body, crc) = bytes.split_at(bytes.len() - 4);
        if crc32fast::hash(body) != u32::from_le_bytes(crc.try_into().unwrap()) {
            return Err(corrupt("checksum mismatch (truncated or corrupted)"));
        }
        let mut r = Reader(body);
        if r.take(8)? != MAGIC {
            return Err(corrupt("not an FMU state of this runtime (bad magic)"));
        }
        let version = r.u32()?;
        if version != FORMAT_VERSION {
            return Err(corrupt(&format!("format version {version}, this binary reads {FORMAT_VERSION}")));
        }
        let n = r.u32()? as usize;
        let blob_guid = std::str::from_utf8(r.take(n)?).map_err(|_| corrupt("GUID is not UTF-8"))?;
        if blob_guid != guid {
            return Err(corrupt(&format!("made by GUID {blob_guid}, this FMU is {guid}")));
        }
        let flags = r.take(3)?;
        let state = State::from_code(flags[0]).ok_or_else(|| corrupt(&format!("state code {}", flags[0])))?;
        let flag = |i: usize, name: &str| match flags[i] {
            0 | 1 => Ok(flags[i] == 1),
            other => Err(corrupt(&format!("{name} flag {other} is neither 0 nor 1"))),
        };
        let (terminated, stop_defined) = (flag(1, "terminated")?, flag(2, "stop time")?);
        let (time, start_time, stop) = (r.f64()?, r.f64()?, r.f64()?);
        let count = r.u32()? as usize;
        if count != M::Var::ALL.len() {
            return Err(corrupt(&format!("{count} values, the model has {}", M::Var::ALL.len())));
        }
        let slots = (0..count).map(|_| r.f64()).collect::<Result<Vec<_>, _>>()?;
        let declared = M::INPUT_DERIVATIVES;
        let expected = declared.max_order * declared.variables.len();
        let count = r.u32()? as usize;
        if count != expected {
            return Err(corrupt(&format!("{count} input derivatives, the model has {expected}")));
        }
        let derivatives = (0..count).map(|_| r.f64()).collect::<Result<Vec<_>, _>>()?;
        if !r.0.is_empty() {
            return Err(corrupt(&format!("{} trailing bytes", r.0.len())));
        }
        let snapshot = Snapshot {
            guid: guid.to_string(),
            state,
            terminated,
            time,
            start_time,
            stop_time: stop_defined.then_some(stop),
            values: Values::from_slots(slots).ok_or_else(|| corrupt("value count"))?,
            input_derivatives: InputDerivatives::from_slice(declared, &derivatives)
                .ok_or_else(|| corrupt("input derivative count"))?,
        };
        snapshot.check_content().map_err(|why| corrupt(&why))?;
        Ok(snapshot)
    }

    /// Is this a state the FMU could have reached through its own calls? The checks are the ones those
    /// calls make, not a second copy: each value against its declaration as the setters check it
    /// ([`Variable::check_value`](crate::model::Variable::check_value)), the times as fmi2SetupExperiment,
    /// fmi2DoStep and fmi2SetTime check them, the parameters together as fmi2ExitInitializationMode checks them
    /// ([`Model::validate`]), and a state code the state machine can be in.
    pub(crate) fn check_content(&self) -> Result<(), String> {
        if matches!(self.state, State::Fatal | State::Error) {
            // Fatal: fmi2GetFMUstate is not allowed there; Error: no call leads to it (fmi2/state_machine/mod.rs).
            return Err(format!("an instance in state {:?} cannot be restored", self.state));
        }
        // fmi2Terminated is set by a failed step and kept until fmi2Reset.
        if self.terminated != (self.state == State::StepFailed) && self.state != State::Terminated {
            return Err(format!(
                "terminated = {} in state {:?} (only a failed step sets it)",
                self.terminated, self.state
            ));
        }
        check_experiment(self.start_time, self.stop_time)?;
        let time = self.time;
        check_time(time, self.start_time)?;
        let initialized = !matches!(self.state, State::Instantiated | State::InitializationMode);
        if !initialized && time != self.start_time {
            return Err(format!("time = {time:?} differs from startTime = {:?} before any step", self.start_time));
        }
        // fmi2DoStep never ends past the stop time, but model exchange's fmi2SetTime may go there (an
        // integrator evaluates past the end and interpolates back, time.rs) and a state taken there must
        // read back: only the states of a co-simulation step are held to it (Terminated may be either's).
        let stepped = matches!(self.state, State::StepComplete | State::StepFailed);
        if let Some(stop) = self.stop_time.filter(|&stop| stepped && is_past_stop(time, stop)) {
            return Err(format!("time = {time:?} is past stopTime = {stop:?}"));
        }
        if let Some(why) = M::Var::ALL.iter().find_map(|&v| v.spec().check_value(self.values.real(v))) {
            return Err(why);
        }
        // As fmi2SetRealInputDerivatives checks them.
        if let Some(d) = self.input_derivatives.as_slice().iter().find(|d| !d.is_finite()) {
            return Err(format!("an input derivative is {d:?}, not a finite number"));
        }
        if initialized {
            M::validate(&self.values)?;
        }
        Ok(())
    }
}

struct Reader<'a>(&'a [u8]);

impl<'a> Reader<'a> {
    fn take(&mut self, n: usize) -> Result<&'a [u8], Notice> {
        if self.0.len() < n {
            return Err(error("serialized FMU state refused: truncated"));
        }
        let (head, tail) = self.0.split_at(n);
        self.0 = tail;
        Ok(head)
    }
    fn u32(&mut self) -> Result<u32, Notice> {
        Ok(u32::from_le_bytes(self.take(4)?.try_into().unwrap()))
    }
    fn f64(&mut self) -> Result<f64, Notice> {
        Ok(f64::from_le_bytes(self.take(8)?.try_into().unwrap()))
    }
}
