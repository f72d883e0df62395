//! Reading a record's header and body in one pass over its line: a
//! deserializer that hands the body's type every field of the line but the
//! header's, which it takes out into [`HeaderSlots`] on the way. (Reading
//! the header in a pass of its own skipped the whole line once more: a
//! twentieth of a design sweep's run.)

use std::collections::BTreeMap;

use serde::de::value::{BorrowedStrDeserializer, StringDeserializer};
use serde::de::{self, DeserializeSeed, Deserializer, MapAccess, Visitor};
use serde::Deserialize;

use super::record::Header;
use crate::records::Descriptors;

/// The header's fields as the pass finds them.
#[derive(Default)]
pub(crate) struct HeaderSlots {
    case: Option<usize>,
    variant: Option<usize>,
    buoy: Option<String>,
    parameters: Option<BTreeMap<String, f64>>,
    descriptors: Option<Descriptors>,
}

impl HeaderSlots {
    /// The header, once the pass is over; a missing field is an error of
    /// the same kind serde's derive gives.
    pub fn header<E: de::Error>(self) -> Result<Header, E> {
        Ok(Header {
            case: self.case.ok_or_else(|| E::missing_field("case"))?,
            variant: self.variant.ok_or_else(|| E::missing_field("variant"))?,
            buoy: self.buoy.ok_or_else(|| E::missing_field("buoy"))?,
            parameters: self
                .parameters
                .ok_or_else(|| E::missing_field("parameters"))?,
            descriptors: self.descriptors,
        })
    }

    /// Takes the value of `key` if it is a header field; false otherwise
    /// (the value is then still to be read).
    fn take<'de, M: MapAccess<'de>>(&mut self, key: &str, map: &mut M) -> Result<bool, M::Error> {
        match key {
            "case" => self.case = Some(map.next_value()?),
            "variant" => self.variant = Some(map.next_value()?),
            "buoy" => self.buoy = Some(map.next_value()?),
            "parameters" => self.parameters = Some(map.next_value()?),
            "descriptors" => self.descriptors = map.next_value()?,
            _ => return Ok(false),
        }
        Ok(true)
    }
}

/// A deserializer of a record line's top-level object that keeps the
/// header's fields from the body's type.
pub(crate) struct Tap<'h, D> {
    /// The line's deserializer.
    pub inner: D,
    /// Where the header's fields go.
    pub head: &'h mut HeaderSlots,
}

impl<'de, D: Deserializer<'de>> Deserializer<'de> for Tap<'_, D> {
    type Error = D::Error;

    fn deserialize_any<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, D::Error> {
        self.inner.deserialize_map(TapVisitor {
            visitor,
            head: self.head,
        })
    }

    fn deserialize_struct<V: Visitor<'de>>(
        self,
        _name: &'static str,
        _fields: &'static [&'static str],
        visitor: V,
    ) -> Result<V::Value, D::Error> {
        self.deserialize_any(visitor)
    }

    serde::forward_to_deserialize_any! {
        bool i8 i16 i32 i64 i128 u8 u16 u32 u64 u128 f32 f64 char str string
        bytes byte_buf option unit unit_struct newtype_struct seq tuple
        tuple_struct map enum identifier ignored_any
    }
}

/// The body's visitor, given the line's map with the header taken out.
struct TapVisitor<'h, V> {
    visitor: V,
    head: &'h mut HeaderSlots,
}

impl<'de, V: Visitor<'de>> Visitor<'de> for TapVisitor<'_, V> {
    type Value = V::Value;

    fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        self.visitor.expecting(f)
    }

    fn visit_map<M: MapAccess<'de>>(self, map: M) -> Result<V::Value, M::Error> {
        self.visitor.visit_map(TapMap {
            map,
            head: self.head,
        })
    }
}

/// The line's map without the header's entries.
struct TapMap<'h, M> {
    map: M,
    head: &'h mut HeaderSlots,
}

impl<'de, M: MapAccess<'de>> MapAccess<'de> for TapMap<'_, M> {
    type Error = M::Error;

    fn next_key_seed<K: DeserializeSeed<'de>>(
        &mut self,
        seed: K,
    ) -> Result<Option<K::Value>, M::Error> {
        loop {
            let Some(key) = self.map.next_key::<Key<'de>>()? else {
                return Ok(None);
            };
            if self.head.take(key.as_str(), &mut self.map)? {
                continue;
            }
            // A key borrowed from the line stays borrowed (a flattened
            // body buffers its keys).
            return match key {
                Key::Borrowed(k) => seed.deserialize(BorrowedStrDeserializer::new(k)),
                Key::Owned(k) => seed.deserialize(StringDeserializer::new(k)),
            }
            .map(Some);
        }
    }

    fn next_value_seed<T: DeserializeSeed<'de>>(&mut self, seed: T) -> Result<T::Value, M::Error> {
        self.map.next_value_seed(seed)
    }

    fn size_hint(&self) -> Option<usize> {
        None
    }
}

/// A key of the line: borrowed from it unless it had escapes.
enum Key<'de> {
    Borrowed(&'de str),
    Owned(String),
}

impl Key<'_> {
    fn as_str(&self) -> &str {
        match self {
            Key::Borrowed(k) => k,
            Key::Owned(k) => k,
        }
    }
}

impl<'de> Deserialize<'de> for Key<'de> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct KeyVisitor;
        impl<'de> Visitor<'de> for KeyVisitor {
            type Value = Key<'de>;
            fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str("a field name")
            }
            fn visit_borrowed_str<E: de::Error>(self, k: &'de str) -> Result<Key<'de>, E> {
                Ok(Key::Borrowed(k))
            }
            fn visit_str<E: de::Error>(self, k: &str) -> Result<Key<'de>, E> {
                Ok(Key::Owned(k.to_string()))
            }
            fn visit_string<E: de::Error>(self, k: String) -> Result<Key<'de>, E> {
                Ok(Key::Owned(k))
            }
        }
        d.deserialize_str(KeyVisitor)
    }
}
