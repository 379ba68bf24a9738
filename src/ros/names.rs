//! What the node accepts as its node name, a robot's namespace and its DDS domain id,
//! checked before anything runs (pure functions, no I/O; the CLI says where a bad value
//! came from).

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

/// Check a robot namespace (`/walker1`, `/lab/walker1`; slashes at either end are
/// ignored) against the rules ROS 2 itself enforces (rmw's `rmw_validate_namespace`):
/// every token between slashes is non-empty, of ASCII letters, digits and underscores,
/// and does not start with a digit; and there is at least one token (the robot's topics
/// and `<ns>/base_link` frame need one). (The design article's stricter advice, no
/// repeated or trailing underscore, is not enforced by ROS 2, so not here either.) The
/// error names the namespace, the token and the rule broken.
pub fn check_namespace(ns: &str) -> Result<(), String> {
    let trimmed = ns.trim_matches('/');
    let broken = |rule: String| {
        Err(format!(
            "namespace {ns:?} is not a valid ROS 2 name: {rule} (a namespace is \
             tokens between slashes, each of ASCII letters, digits and underscores, \
             not starting with a digit)"
        ))
    };
    if trimmed.is_empty() {
        return broken("it has no token; give one such as walker1".into());
    }
    for token in trimmed.split('/') {
        if token.is_empty() {
            return broken("it has an empty token (`//`)".into());
        }
        if let Err(rule) = check_token(token) {
            return broken(format!("token {token:?} {rule}"));
        }
    }
    Ok(())
}

/// Longest node name rmw accepts (`RMW_NODE_NAME_MAX_NAME_LENGTH`).
pub const MAX_NODE_NAME_LEN: usize = 255;

/// A node name (`--node-name`): one token of ASCII letters, digits and underscores, not
/// starting with a digit, at most [`MAX_NODE_NAME_LEN`] long, as rmw's
/// `rmw_validate_node_name` has it (so no slash: the node's namespace is `/`). The error
/// names the rule broken.
pub fn node_name(text: &str) -> Result<String, String> {
    if text.is_empty() {
        return Err("is empty; give one such as gelsim_lab".into());
    }
    if text.len() > MAX_NODE_NAME_LEN {
        return Err(format!(
            "is {} characters long; a node name has at most {MAX_NODE_NAME_LEN}",
            text.len()
        ));
    }
    check_token(text).map_err(|rule| {
        format!(
            "{text:?} {rule} (a node name is ASCII letters, digits and underscores, not \
             starting with a digit)"
        )
    })?;
    Ok(text.to_string())
}

/// One non-empty name token: the rule it breaks, if any.
fn check_token(token: &str) -> Result<(), String> {
    if let Some(c) = token
        .chars()
        .find(|c| !(c.is_ascii_alphanumeric() || *c == '_'))
    {
        return Err(format!("has {c:?}"));
    }
    if token.starts_with(|c: char| c.is_ascii_digit()) {
        return Err("starts with a digit".into());
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The design article's examples (those that apply to a namespace, which has no
    /// `~` or `{}` substitutions here), and what the node adds.
    #[test]
    fn namespaces_follow_the_ros_2_token_rules() {
        for good in [
            "walker1",
            "/walker1",
            "/walker1/",
            "/lab/walker_1",
            "_hidden",
            "Foo/BAR",
            // Accepted by rmw, as they were by the node before these checks.
            "/robot__1",
            "/walker_",
            "/_",
        ] {
            assert_eq!(check_namespace(good), Ok(()), "{good}");
        }
        let cases = [
            ("/my-walker", r#"token "my-walker" has '-'"#),
            ("/2w", r#"token "2w" starts with a digit"#),
            ("/123", r#"token "123" starts with a digit"#),
            ("/foo bar", r#"token "foo bar" has ' '"#),
            ("/foo//bar", "it has an empty token (`//`)"),
            ("/~", r#"token "~" has '~'"#),
            ("/", "it has no token; give one such as walker1"),
            ("", "it has no token"),
        ];
        for (bad, why) in cases {
            let err = check_namespace(bad).unwrap_err();
            assert!(
                err.starts_with(&format!(
                    "namespace {bad:?} is not a valid ROS 2 name: {why}"
                )),
                "{bad}: {err}"
            );
        }
    }

    #[test]
    fn node_names_are_one_token() {
        for good in ["gelsim", "gelsim_2", "_lab", "Sim"] {
            assert_eq!(node_name(good), Ok(good.to_string()));
        }
        let cases = [
            ("gelsim-2", r#""gelsim-2" has '-'"#),
            ("2gelsim", r#""2gelsim" starts with a digit"#),
            ("lab/gelsim", r#""lab/gelsim" has '/'"#),
            ("", "is empty"),
        ];
        let long = "n".repeat(MAX_NODE_NAME_LEN + 1);
        assert!(
            node_name(&long)
                .unwrap_err()
                .starts_with("is 256 characters long")
        );
        assert!(node_name(&long[1..]).is_ok());
        for (bad, why) in cases {
            let err = node_name(bad).unwrap_err();
            assert!(err.starts_with(why), "{bad}: {err}");
        }
    }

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
