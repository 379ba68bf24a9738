//! Deserialising `kind`-tagged enums without losing the key path and position of errors.
//!
//! serde's derived internally tagged enums buffer the whole mapping before they see the tag,
//! so a wrong type inside `robot:` is reported without its key or line. Here the mapping is
//! read in place: entries before `kind` are buffered (and errors in them name their key),
//! everything after `kind` is deserialised straight from the YAML deserializer, which keeps
//! the key path, line and column.

use std::marker::PhantomData;

use serde::de::value::{MapAccessDeserializer, StrDeserializer};
use serde::de::{self, DeserializeSeed, Deserializer, MapAccess, Visitor};
use serde_norway::Value;

/// A variant that takes no keys besides `kind` (e.g. `kind: off`).
#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct NoFields {}

/// The tag key.
const TAG: &str = "kind";

/// An enum whose variant is chosen by a `kind` key in its mapping.
pub(crate) trait Tagged: Sized {
    /// What the mapping describes, for messages (e.g. "a robot").
    const EXPECTING: &'static str;
    /// Accepted `kind` values.
    const KINDS: &'static [&'static str];
    /// Deserialise the variant `kind` (one of [`Tagged::KINDS`]) from the other entries.
    fn variant<'de, D: Deserializer<'de>>(kind: &str, rest: D) -> Result<Self, D::Error>;
}

/// Deserialise a [`Tagged`] enum from a mapping.
pub(crate) fn deserialize<'de, T: Tagged, D: Deserializer<'de>>(d: D) -> Result<T, D::Error> {
    d.deserialize_map(TaggedVisitor(PhantomData))
}

struct TaggedVisitor<T>(PhantomData<T>);

impl<'de, T: Tagged> Visitor<'de> for TaggedVisitor<T> {
    type Value = T;

    fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        write!(
            f,
            "{} (a mapping with `{TAG}: {}`)",
            T::EXPECTING,
            T::KINDS.join("|")
        )
    }

    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<T, A::Error> {
        let mut before = Vec::new();
        let kind: String = loop {
            match map.next_key::<String>()? {
                None => return Err(de::Error::missing_field(TAG)),
                Some(key) if key == TAG => break map.next_value()?,
                Some(key) => {
                    let value: Value = map.next_value()?;
                    before.push((key, value));
                }
            }
        };
        if !T::KINDS.contains(&kind.as_str()) {
            return Err(de::Error::unknown_variant(&kind, T::KINDS));
        }
        let rest = Chain {
            before: before.into_iter(),
            pending: None,
            live: map,
        };
        T::variant(&kind, MapAccessDeserializer::new(rest))
    }
}

/// The entries read before the tag, then the rest of the live mapping.
struct Chain<A> {
    before: std::vec::IntoIter<(String, Value)>,
    pending: Option<(String, Value)>,
    live: A,
}

impl<'de, A: MapAccess<'de>> MapAccess<'de> for Chain<A> {
    type Error = A::Error;

    fn next_key_seed<K: DeserializeSeed<'de>>(
        &mut self,
        seed: K,
    ) -> Result<Option<K::Value>, A::Error> {
        match self.before.next() {
            Some((key, value)) => {
                let k = seed.deserialize(StrDeserializer::<A::Error>::new(&key))?;
                self.pending = Some((key, value));
                Ok(Some(k))
            }
            None => self.live.next_key_seed(seed),
        }
    }

    fn next_value_seed<V: DeserializeSeed<'de>>(&mut self, seed: V) -> Result<V::Value, A::Error> {
        match self.pending.take() {
            Some((key, value)) => seed
                .deserialize(value)
                .map_err(|e| de::Error::custom(format_args!("{key}: {e}"))),
            None => self.live.next_value_seed(seed),
        }
    }
}
