//! What the node accepts as its DDS domain id, checked before anything runs (pure
//! functions, no I/O; the CLI says where a bad value came from).

/// Highest ROS 2 domain id: with the default RTPS port mapping (port base 7400, domain
/// gain 250) every port of a higher domain is past 65535.
pub const MAX_DOMAIN_ID: u16 = 232;

/// A domain id given as text (`--domain-id`, `ROS_DOMAIN_ID`): an integer in
/// [0, [`MAX_DOMAIN_ID`]]; the error says what is allowed (the caller names the source).
pub fn domain_id(text: &str) -> Result<u16, String> {
    text.parse::<u16>()
        .ok()
        .filter(|id| *id <= MAX_DOMAIN_ID)
        .ok_or_else(|| {
            format!(
                "must be an integer in [0, {MAX_DOMAIN_ID}] (the ROS 2 domain ids with the \
                 default port mapping)"
            )
        })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn domain_ids_are_the_integers_0_to_232() {
        assert_eq!(domain_id("0"), Ok(0));
        assert_eq!(domain_id("232"), Ok(232));
        for bad in ["233", "-1", "65536", "1.5", "", " 7", "abc"] {
            let err = domain_id(bad).unwrap_err();
            assert!(err.contains("[0, 232]"), "{bad:?}: {err}");
        }
    }
}
