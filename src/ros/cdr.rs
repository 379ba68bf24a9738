//! ROS 2 CDR: the serialised form of a message as rmw writes it into a DDS sample and
//! rosbag2 into a bag: the 4-byte encapsulation header `00 01 00 00` (CDR_LE, XCDR1)
//! followed by plain little-endian CDR of the fields in declaration order, each primitive
//! aligned to its size counted from the end of the header (strings as u32 length with the
//! NUL, sequences as u32 count, fixed arrays without a count).

use byteorder::LittleEndian;
use serde::Serialize;
use serde::de::DeserializeOwned;

/// The CDR_LE encapsulation header (representation id 0x0001, options 0).
pub const CDR_LE_HEADER: [u8; 4] = [0x00, 0x01, 0x00, 0x00];

/// Why a message could not be (de)serialised.
#[derive(Debug, thiserror::Error)]
pub enum CdrError {
    /// The encapsulation header is missing or not CDR_LE.
    #[error("not a CDR_LE payload: encapsulation header {0:02x?} (expected 00 01 00 00)")]
    Header(Vec<u8>),
    /// The body does not (de)serialise.
    #[error("CDR: {0}")]
    Body(#[from] cdr_encoding::Error),
}

/// `msg` as a ROS 2 CDR payload, header included.
pub fn to_cdr<M: Serialize>(msg: &M) -> Result<Vec<u8>, CdrError> {
    let mut out = Vec::with_capacity(64);
    to_cdr_into(msg, &mut out)?;
    Ok(out)
}

/// `msg` as a ROS 2 CDR payload, written over `out` (cleared first; reuse it to save
/// allocations).
pub fn to_cdr_into<M: Serialize>(msg: &M, out: &mut Vec<u8>) -> Result<(), CdrError> {
    out.clear();
    out.extend_from_slice(&CDR_LE_HEADER);
    // A fresh serializer counts alignment from where it starts: the end of the header.
    cdr_encoding::to_writer::<M, LittleEndian, _>(&mut *out, msg)?;
    Ok(())
}

/// A message from a ROS 2 CDR payload (CDR_LE only, which is what gelsim writes).
pub fn from_cdr<M: DeserializeOwned>(payload: &[u8]) -> Result<M, CdrError> {
    match payload.get(..4) {
        Some(h) if h == CDR_LE_HEADER => {}
        other => return Err(CdrError::Header(other.unwrap_or(payload).to_vec())),
    }
    let (msg, _) = cdr_encoding::from_bytes::<M, LittleEndian>(&payload[4..])?;
    Ok(msg)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ros::messages::{
        Header, MagneticField, Point, Pose, PoseStamped, Quaternion, TFMessage, Time,
        TransformStamped,
    };

    fn le(values: &[f64]) -> Vec<u8> {
        values.iter().flat_map(|v| v.to_le_bytes()).collect()
    }

    #[test]
    fn pose_stamped_bytes_are_the_ros_2_layout() {
        let msg = PoseStamped {
            header: Header {
                stamp: Time { sec: 7, nanosec: 5 },
                frame_id: "map".into(),
            },
            pose: Pose {
                position: Point {
                    x: 1.0,
                    y: 2.0,
                    z: 3.0,
                },
                orientation: Quaternion {
                    x: 0.0,
                    y: 0.0,
                    z: 0.5,
                    w: 0.75,
                },
            },
        };
        let mut expected = vec![0, 1, 0, 0];
        expected.extend(7i32.to_le_bytes());
        expected.extend(5u32.to_le_bytes());
        expected.extend(4u32.to_le_bytes());
        expected.extend(b"map\0");
        // 16 bytes after the header: the float64s need no padding.
        expected.extend(le(&[1.0, 2.0, 3.0, 0.0, 0.0, 0.5, 0.75]));
        let bytes = to_cdr(&msg).unwrap();
        assert_eq!(bytes, expected);
        assert_eq!(bytes.len(), 76);
        assert_eq!(from_cdr::<PoseStamped>(&bytes).unwrap(), msg);

        // An odd-length frame_id: the position is padded to 8 from the header's end.
        let odd = PoseStamped {
            header: Header {
                frame_id: "odom".into(),
                ..Header::default()
            },
            ..PoseStamped::default()
        };
        let bytes = to_cdr(&odd).unwrap();
        assert_eq!(bytes.len(), 4 + 12 + 5 + 7 + 56);
        assert_eq!(&bytes[4 + 12..4 + 17], b"odom\0");
        assert_eq!(&bytes[4 + 17..4 + 24], &[0u8; 7]);
    }

    #[test]
    fn fixed_arrays_have_no_count_and_sequences_do() {
        let b = MagneticField::default();
        let bytes = to_cdr(&b).unwrap();
        // header: 8 (stamp) + 4 (len 1) + 1 ("\0") → 13, pad to 16; 3 + 9 float64.
        assert_eq!(bytes.len(), 4 + 16 + 12 * 8);
        let tf = TFMessage {
            transforms: vec![TransformStamped::default(), TransformStamped::default()],
        };
        let bytes = to_cdr(&tf).unwrap();
        assert_eq!(&bytes[4..8], &2u32.to_le_bytes());
        assert_eq!(from_cdr::<TFMessage>(&bytes).unwrap(), tf);
        assert!(matches!(
            from_cdr::<TFMessage>(&[0, 0, 0, 0, 0]),
            Err(CdrError::Header(_))
        ));
    }
}
