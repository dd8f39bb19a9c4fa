//! The controller file of a vehicle configuration (issue 23): the validated model's FRSMC
//! channels, as the law crate's [`Controller`], written in its binary format. One writer,
//! from the numbers the simulation multiplies by: nothing is derived a second time here.

use frsmc_law::controller::{
    AnyController, ChannelSpec, Controller, EstimatorSpec, GuidanceBlock, LoadError, MAX_FILE_BYTES,
};

use crate::config::{PlantSpec, SystemConfig};
use crate::dynamics::Dynamics;
use crate::error::{Error, Result};
use crate::model::{system_parts, system_settings, Channel, Estimator, Law, Model, VehicleFrame};
use crate::vehicle::{nps_auv2, remus100, NpsAuv2, Remus100, Vehicle, VehiclePlant, VehiclePlantConfig};

/// The controller file of a general-form vehicle configuration: every check of a run first,
/// then each channel's law, limits, delay, trim and reference model.
///
/// # Errors
/// Any error of the configuration, named as a run names it; or a channel the file cannot
/// carry (a baseline channel, a continuous law, the classic surface, channels of different
/// sample times, schedules on different speeds), named by its field.
pub fn export_controller(cfg: &SystemConfig) -> Result<Vec<u8>> {
    cfg.validate()?;
    match &cfg.plant {
        PlantSpec::Remus100(p) => vehicle::<Remus100, { remus100::STATES }, { remus100::COMMANDS }>(p, cfg),
        PlantSpec::NpsAuv2(p) => vehicle::<NpsAuv2, { nps_auv2::STATES }, { nps_auv2::COMMANDS }>(p, cfg),
        _ => Err(Error::invalid(
            "plant.type",
            "not a vehicle",
            "the controller file is written for a vehicle's autopilot (plant.type = \"remus100\" or \"nps_auv2\")",
        )),
    }
}

/// Reads a controller file as the vehicle's runtime does.
///
/// # Errors
/// [`Error::Invalid`] on `controller`, with the reason (truncated, corrupted, another version).
pub fn read_controller(bytes: &[u8]) -> Result<AnyController> {
    AnyController::read(bytes)
        .map_err(|e: LoadError| Error::invalid("controller", format!("{} bytes", bytes.len()), &e.to_string()))
}

fn vehicle<V: Vehicle<N, M>, const N: usize, const M: usize>(
    p: &VehiclePlantConfig<V::Config>,
    cfg: &SystemConfig,
) -> Result<Vec<u8>> {
    let plant = VehiclePlant::<V, N, M>::try_new(p)?;
    let frame = VehicleFrame::of(&plant);
    // The file's channel size is the run's: every channel at the size the core runs them (a
    // 3-state channel beside the 4-state diving block with heave comes padded to 4 by the
    // scenario, a zero coefficient), so the file holds what the simulation multiplied by.
    let nc = cfg.channels.iter().find_map(|c| c.frsmc()).map_or(3, |c| c.states.len());
    // validate() has refused every other count and size
    match (cfg.channels.len(), nc) {
        (1, 4) => write::<_, N, M, 4, 1>(plant, cfg, &frame),
        (_, 4) => write::<_, N, M, 4, 2>(plant, cfg, &frame),
        (1, _) => write::<_, N, M, 3, 1>(plant, cfg, &frame),
        _ => write::<_, N, M, 3, 2>(plant, cfg, &frame),
    }
}

fn write<P: Dynamics<N, M>, const N: usize, const M: usize, const NC: usize, const C: usize>(
    plant: P,
    cfg: &SystemConfig,
    frame: &VehicleFrame<N, M>,
) -> Result<Vec<u8>> {
    let (channels, inputs, x0) = system_parts::<N, M, NC, C>(cfg, Some(frame))?;
    let model = Model::<P, N, M, NC, C>::assemble(plant, channels, inputs, x0, system_settings(cfg))?;
    let mut specs = Vec::with_capacity(C);
    for (j, ch) in model.channels.iter().enumerate() {
        specs.push(channel_spec(ch, j, frame, cfg)?);
    }
    let sample_time = model.channels[0].sampling.period;
    if let Some(j) = model.channels.iter().position(|c| c.sampling.period != sample_time) {
        return Err(Error::invalid(
            format!("channels[{j}].law.sample_time"),
            model.channels[j].sampling.period,
            &format!(
                "must equal channels[0].law.sample_time = {sample_time}: the controller steps every channel at once"
            ),
        ));
    }
    // The step takes one speed: every scheduled channel must read the same one.
    let speed_of = |c: &ChannelSpec<NC>| c.law.schedule.as_ref().map(|s| (s.state, s.offset));
    if let Some(first) = specs.iter().find_map(speed_of) {
        if let Some(j) = specs.iter().position(|c| speed_of(c).is_some_and(|s| s != first)) {
            return Err(Error::invalid(
                format!("channels[{j}].law.schedule.state"),
                speed_of(&specs[j]).map_or(0, |s| s.0),
                &format!(
                    "must read the speed the other scheduled channels read (state {}, offset {}): the controller \
                     takes one speed",
                    first.0, first.1
                ),
            ));
        }
    }
    let mut controller = Controller::new(sample_time, &specs)
        .ok_or_else(|| Error::shape("channels", "1 to 4 channels", format!("{C} channels")))?;
    if let Some(g) = &cfg.guidance {
        controller = with_guidance(controller, g, &model)?;
    }
    let mut buf = vec![0u8; MAX_FILE_BYTES];
    let n = controller
        .write(&mut buf)
        .map_err(|e| Error::invalid("channels", format!("{} bytes", e.need), "do not fit a controller file"))?;
    buf.truncate(n);
    Ok(buf)
}

/// The controller with a mission's guidance: the run's own checks of it (those of a guided
/// run, against this model), the runtime's waypoints and settings, and the plant's operating
/// point the references are taken about; the guided channels take their references from it
/// (no reference model of their own).
fn with_guidance<P: Dynamics<N, M>, const N: usize, const M: usize, const NC: usize, const C: usize>(
    mut controller: Controller<NC>,
    g: &crate::guidance::GuidedChannels,
    model: &Model<P, N, M, NC, C>,
) -> Result<Controller<NC>> {
    let guided = crate::guidance::GuidedReference::new(g, C, N, M, model.h, 0)?;
    let offset = model.plant.state_offset();
    let [_, _, depth, psi] = g.states;
    let (heading, depth_channel) = guided.channels();
    for j in core::iter::once(heading).chain(depth_channel) {
        controller.channels[j].reference = None;
    }
    #[allow(clippy::cast_possible_truncation)] // channel indices < MAX_CHANNELS
    let block = GuidanceBlock::of(
        guided.guidance().runtime(),
        g.sample_time,
        (heading as u32, depth_channel.map(|d| d as u32)),
        (offset[psi], offset[depth]),
        g.propeller_input.is_some(),
    );
    controller
        .with_guidance(block)
        .ok_or_else(|| Error::invalid("guidance.heading_channel", heading, "must name one of the file's channels"))
}

/// One channel of the file: the law as the model holds it.
fn channel_spec<const N: usize, const M: usize, const NC: usize>(
    ch: &Channel<'_, NC>,
    j: usize,
    frame: &VehicleFrame<N, M>,
    cfg: &SystemConfig,
) -> Result<ChannelSpec<NC>> {
    let law = match &ch.law {
        Law::Frsmc(l) => l,
        Law::Baseline(_) | Law::Zigzag(_) | Law::Linked(_) => {
            return Err(Error::invalid(
                format!("channels[{j}].kind"),
                if matches!(ch.law, Law::Zigzag(_)) { "zigzag" } else { "baseline" },
                "has no controller file: the file carries FRSMC channels",
            ))
        }
    };
    if !law.sampled() {
        return Err(Error::invalid(
            format!("channels[{j}].law.sampled"),
            false,
            "must be true: the controller file carries a sampled law (the continuous law runs at every \
             integration stage, not on a computer)",
        ));
    }
    if !law.digital() {
        // A held law's integral (eq. 5) is integrated with the plant between the samples;
        // the runtime advances it at the samples only, as the digital law does.
        return Err(Error::invalid(
            format!("channels[{j}].law.discretization"),
            "held",
            "must be \"digital\": a held law's integral runs with the plant between the samples, which the \
             controller does not see",
        ));
    }
    if law.surface.classic {
        return Err(Error::invalid(
            format!("channels[{j}].surface.kind"),
            "classic",
            "must be \"integral\": the classic surface's law feeds forward dy_d/dt, which the controller does not \
             receive",
        ));
    }
    // The file carries each estimator kind's runtime: a new kind stops this match compiling,
    // on purpose, until the file (a new VERSION) carries it or export refuses it.
    let estimator = match &ch.estimator {
        Estimator::Direct => None,
        Estimator::Instruments(stage, initial) => {
            Some(EstimatorSpec { estimator: *stage.runtime(), initial: *initial })
        }
    };
    let states = ch.measurement.states;
    let reference = match cfg.channels.get(j) {
        Some(crate::config::SystemChannel::Frsmc(c)) => c.reference.reference_model(),
        _ => None,
    };
    #[allow(clippy::cast_possible_truncation)] // state and input indices < 20
    Ok(ChannelSpec {
        law: *law,
        limits: *ch.limits,
        delay: ch.sensor.is_some_and(|s| s.delay),
        input: ch.input as u32,
        states: states.map(|s| s as u32),
        x_trim: nalgebra::SVector::from_fn(|i, _| frame.state[states[i]]),
        u_trim: frame.command[ch.input],
        reference,
        estimator,
    })
}
