//! Version 3's guidance block of the controller file: written and read back to the same
//! guidance (the same legs, bit for bit), absent as one byte, and a bad tag, channel or
//! setting refused naming the field.

#![allow(clippy::unwrap_used, clippy::cast_precision_loss)]

mod common;

use frsmc_law::controller::{Controller, GuidanceBlock, LoadError, MAX_FILE_BYTES};
use frsmc_law::guidance::{EstimateOnSwitch, Guidance, GuidanceSpec, SteeringLaw, SwitchRule, Waypoint};
use frsmc_law::Libm;

fn mission(n: usize) -> Guidance {
    let spec = GuidanceSpec {
        law: SteeringLaw::Ilos,
        lookahead: 20.0,
        gain: 0.5,
        switching: SwitchRule::Circle,
        acceptance_radius: 5.0,
        observer_gain: 1.0,
        max_rate: 5f64.to_radians(),
        max_depth_rate: 0.5,
        estimate_on_switch: EstimateOnSwitch::Reset,
        adapt_in_band: false,
        acquire_band: 10.0,
        acquire_time: 600.0,
    };
    // a lawnmower of 200 m lines, 50 m apart, each leg its own depth and rpm
    let w: Vec<Waypoint> = (0..n)
        .map(|k| Waypoint {
            north: if matches!(k % 4, 1 | 2) { 200.0 } else { 0.1 },
            east: (k / 2) as f64 * 50.0 + 0.3,
            depth: 20.0 + k as f64 / 7.0,
            rpm: 1500.0 + k as f64,
        })
        .collect();
    Guidance::new::<Libm>(&w, &spec).unwrap()
}

fn guided(n: usize) -> Controller<3> {
    let g = mission(n);
    let block = GuidanceBlock::of(&g, 0.02, (0, Some(1)), (0.25, 20.0), true);
    common::example().with_guidance(block).unwrap()
}

/// Where the block starts in a file of `n` waypoints (its layout: 106 bytes and 32 per
/// waypoint, then the checksum).
fn block_at(bytes: &[u8], n: usize) -> usize {
    bytes.len() - 4 - (106 + 32 * n)
}

fn with_crc(mut b: Vec<u8>) -> Vec<u8> {
    let end = b.len() - 4;
    let sum = frsmc_law::crc32::crc32(&b[..end]);
    b[end..].copy_from_slice(&sum.to_le_bytes());
    b
}

#[test]
fn the_guidance_is_read_back_to_the_same_legs() {
    for n in [2, 5, frsmc_law::guidance::MAX_WAYPOINTS] {
        let c = guided(n);
        let bytes = common::bytes_of(&c);
        assert_eq!(bytes.len(), common::example_bytes().len() + 106 + 32 * n - 1);
        let back = Controller::<3>::read(&bytes).unwrap();
        assert_eq!(back, c);
        let g = back.guidance.unwrap();
        assert_eq!(g.waypoints().len(), n);
        let rebuilt = g.build::<Libm>().unwrap();
        // the legs to the bit: azimuths, lengths, depths and rpm (PartialEq on f64 would
        // let -0.0 equal 0.0; the bits do not)
        let bits = |g: &Guidance| {
            g.legs()
                .iter()
                .flat_map(|l| [l.azimuth, l.length, l.cos, l.sin, l.depth[0], l.depth[1], l.rpm])
                .map(f64::to_bits)
                .collect::<Vec<_>>()
        };
        assert_eq!(bits(&rebuilt), bits(&mission(n)));
        assert_eq!(rebuilt.spec(), mission(n).spec());
    }
}

#[test]
fn a_file_without_guidance_carries_one_byte_for_it() {
    let bytes = common::example_bytes();
    assert_eq!(bytes[bytes.len() - 5], 0);
    assert_eq!(Controller::<3>::read(&bytes).unwrap().guidance, None);
}

#[test]
fn a_bad_guidance_is_refused_naming_the_field() {
    let bytes = common::bytes_of(&guided(5));
    let at = block_at(&bytes, 5);
    assert_eq!(bytes[at], 1);
    let refused = |offset: usize, v: &[u8]| {
        let mut b = bytes.clone();
        b[at + offset..at + offset + v.len()].copy_from_slice(v);
        Controller::<3>::read(&with_crc(b)).unwrap_err()
    };
    assert_eq!(refused(0, &[2]), LoadError::Invalid { field: "guidance", value: 2 });
    assert_eq!(refused(9, &7u32.to_le_bytes()), LoadError::Invalid { field: "guidance.heading_channel", value: 7 });
    // the depth channel the heading's own
    assert_eq!(refused(13, &0u32.to_le_bytes()), LoadError::Invalid { field: "guidance.depth_channel", value: 0 });
    assert_eq!(refused(34, &[4]), LoadError::Invalid { field: "guidance.law", value: 4 });
    assert_eq!(refused(51, &[2]), LoadError::Invalid { field: "guidance.switching", value: 2 });
    assert_eq!(refused(84, &[3]), LoadError::Invalid { field: "guidance.estimate_on_switch", value: 3 });
    let e = refused(35, &(-1.0f64).to_le_bytes());
    assert_eq!(e, LoadError::Invalid { field: "guidance.lookahead", value: (-1.0f64).to_bits() });
    assert_eq!(refused(102, &1u32.to_le_bytes()), LoadError::Invalid { field: "guidance.waypoints", value: 1 });
    // waypoint 2's depth negative
    let e = refused(106 + 2 * 32 + 16, &(-3.0f64).to_le_bytes());
    assert_eq!(e, LoadError::Invalid { field: "guidance.waypoints.depth", value: 2 });
    assert!(e.to_string().contains("guidance.waypoints.depth"), "{e}");
    let mut buf = vec![0u8; MAX_FILE_BYTES];
    let c = guided(5);
    let block = c.guidance.unwrap();
    // a controller of two channels has no channel 2
    assert!(common::example().with_guidance(GuidanceBlock { heading_channel: 2, ..block }).is_none());
    assert!(c.write(&mut buf).is_ok());
}
