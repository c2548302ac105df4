//! Every number in a serialisable answer, with its path (`runs[0].columns.margin[12]`).
//!
//! serde_json writes NaN and infinity as `null`, the same as an absent `Option`, so walking a
//! `serde_json::Value` cannot tell a non-finite number from a missing one. This is a
//! `serde::Serializer` that produces nothing and hands each `f32`/`f64` it meets, as it is, to
//! a callback.

use serde::ser::{self, Serialize};
use std::fmt;

/// Calls `visit(path, value)` for every floating-point number in `value`.
pub fn for_each_number<T: Serialize + ?Sized>(value: &T, visit: &mut dyn FnMut(&str, f64)) {
    let mut walker = Walker {
        path: String::new(),
        visit,
    };
    // The walker itself never fails; an answer whose own Serialize fails is a bug to see.
    if let Err(e) = value.serialize(&mut walker) {
        panic!("the answer does not serialise: {e}");
    }
}

/// (path, value) of every number in `value` that is NaN or infinite.
pub fn non_finite<T: Serialize + ?Sized>(value: &T) -> Vec<(String, f64)> {
    let mut bad = Vec::new();
    for_each_number(value, &mut |path, v| {
        if !v.is_finite() {
            bad.push((path.to_string(), v));
        }
    });
    bad
}

struct Walker<'a> {
    path: String,
    visit: &'a mut dyn FnMut(&str, f64),
}

impl Walker<'_> {
    fn number(&mut self, v: f64) {
        (self.visit)(&self.path, v);
    }

    /// Runs `f` with `segment` appended to the path.
    fn nested<T: Serialize + ?Sized>(
        &mut self,
        segment: Segment<'_>,
        value: &T,
    ) -> Result<(), Never> {
        let len = self.path.len();
        match segment {
            Segment::Field(name) => {
                if !self.path.is_empty() {
                    self.path.push('.');
                }
                self.path.push_str(name);
            }
            Segment::Index(i) => {
                self.path.push('[');
                self.path.push_str(&i.to_string());
                self.path.push(']');
            }
        }
        let out = value.serialize(&mut *self);
        self.path.truncate(len);
        out
    }
}

enum Segment<'a> {
    Field(&'a str),
    Index(usize),
}

/// The walker's error type: it has none of its own, only what a `Serialize` impl reports.
#[derive(Debug)]
pub struct Never(String);

impl fmt::Display for Never {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for Never {}

impl ser::Error for Never {
    fn custom<T: fmt::Display>(msg: T) -> Self {
        Never(msg.to_string())
    }
}

/// A sequence, tuple, map or struct being walked: its items are numbered (maps: keyed by
/// their serialised key when it is a string).
pub struct Compound<'w, 'a> {
    walker: &'w mut Walker<'a>,
    index: usize,
    key: Option<String>,
}

impl<'w, 'a> Compound<'w, 'a> {
    fn new(walker: &'w mut Walker<'a>) -> Self {
        Compound {
            walker,
            index: 0,
            key: None,
        }
    }

    fn item<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), Never> {
        let i = self.index;
        self.index += 1;
        self.walker.nested(Segment::Index(i), value)
    }
}

impl<'w, 'a> ser::Serializer for &'w mut Walker<'a> {
    type Ok = ();
    type Error = Never;
    type SerializeSeq = Compound<'w, 'a>;
    type SerializeTuple = Compound<'w, 'a>;
    type SerializeTupleStruct = Compound<'w, 'a>;
    type SerializeTupleVariant = Compound<'w, 'a>;
    type SerializeMap = Compound<'w, 'a>;
    type SerializeStruct = Compound<'w, 'a>;
    type SerializeStructVariant = Compound<'w, 'a>;

    fn serialize_bool(self, _: bool) -> Result<(), Never> {
        Ok(())
    }
    fn serialize_i8(self, _: i8) -> Result<(), Never> {
        Ok(())
    }
    fn serialize_i16(self, _: i16) -> Result<(), Never> {
        Ok(())
    }
    fn serialize_i32(self, _: i32) -> Result<(), Never> {
        Ok(())
    }
    fn serialize_i64(self, _: i64) -> Result<(), Never> {
        Ok(())
    }
    fn serialize_u8(self, _: u8) -> Result<(), Never> {
        Ok(())
    }
    fn serialize_u16(self, _: u16) -> Result<(), Never> {
        Ok(())
    }
    fn serialize_u32(self, _: u32) -> Result<(), Never> {
        Ok(())
    }
    fn serialize_u64(self, _: u64) -> Result<(), Never> {
        Ok(())
    }
    fn serialize_f32(self, v: f32) -> Result<(), Never> {
        self.number(f64::from(v));
        Ok(())
    }
    fn serialize_f64(self, v: f64) -> Result<(), Never> {
        self.number(v);
        Ok(())
    }
    fn serialize_char(self, _: char) -> Result<(), Never> {
        Ok(())
    }
    fn serialize_str(self, _: &str) -> Result<(), Never> {
        Ok(())
    }
    fn serialize_bytes(self, _: &[u8]) -> Result<(), Never> {
        Ok(())
    }
    fn serialize_none(self) -> Result<(), Never> {
        Ok(())
    }
    fn serialize_some<T: Serialize + ?Sized>(self, value: &T) -> Result<(), Never> {
        value.serialize(self)
    }
    fn serialize_unit(self) -> Result<(), Never> {
        Ok(())
    }
    fn serialize_unit_struct(self, _: &'static str) -> Result<(), Never> {
        Ok(())
    }
    fn serialize_unit_variant(self, _: &'static str, _: u32, _: &'static str) -> Result<(), Never> {
        Ok(())
    }
    fn serialize_newtype_struct<T: Serialize + ?Sized>(
        self,
        _: &'static str,
        value: &T,
    ) -> Result<(), Never> {
        value.serialize(self)
    }
    fn serialize_newtype_variant<T: Serialize + ?Sized>(
        self,
        _: &'static str,
        _: u32,
        variant: &'static str,
        value: &T,
    ) -> Result<(), Never> {
        self.nested(Segment::Field(variant), value)
    }
    fn serialize_seq(self, _: Option<usize>) -> Result<Self::SerializeSeq, Never> {
        Ok(Compound::new(self))
    }
    fn serialize_tuple(self, _: usize) -> Result<Self::SerializeTuple, Never> {
        Ok(Compound::new(self))
    }
    fn serialize_tuple_struct(
        self,
        _: &'static str,
        _: usize,
    ) -> Result<Self::SerializeTupleStruct, Never> {
        Ok(Compound::new(self))
    }
    fn serialize_tuple_variant(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: usize,
    ) -> Result<Self::SerializeTupleVariant, Never> {
        Ok(Compound::new(self))
    }
    fn serialize_map(self, _: Option<usize>) -> Result<Self::SerializeMap, Never> {
        Ok(Compound::new(self))
    }
    fn serialize_struct(self, _: &'static str, _: usize) -> Result<Self::SerializeStruct, Never> {
        Ok(Compound::new(self))
    }
    fn serialize_struct_variant(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: usize,
    ) -> Result<Self::SerializeStructVariant, Never> {
        Ok(Compound::new(self))
    }
}

impl ser::SerializeSeq for Compound<'_, '_> {
    type Ok = ();
    type Error = Never;
    fn serialize_element<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), Never> {
        self.item(value)
    }
    fn end(self) -> Result<(), Never> {
        Ok(())
    }
}

impl ser::SerializeTuple for Compound<'_, '_> {
    type Ok = ();
    type Error = Never;
    fn serialize_element<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), Never> {
        self.item(value)
    }
    fn end(self) -> Result<(), Never> {
        Ok(())
    }
}

impl ser::SerializeTupleStruct for Compound<'_, '_> {
    type Ok = ();
    type Error = Never;
    fn serialize_field<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), Never> {
        self.item(value)
    }
    fn end(self) -> Result<(), Never> {
        Ok(())
    }
}

impl ser::SerializeTupleVariant for Compound<'_, '_> {
    type Ok = ();
    type Error = Never;
    fn serialize_field<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), Never> {
        self.item(value)
    }
    fn end(self) -> Result<(), Never> {
        Ok(())
    }
}

impl ser::SerializeMap for Compound<'_, '_> {
    type Ok = ();
    type Error = Never;
    fn serialize_key<T: Serialize + ?Sized>(&mut self, key: &T) -> Result<(), Never> {
        // String keys name the entry; other keys (numbers) only number it.
        self.key = serde_json::to_value(key)
            .ok()
            .and_then(|k| k.as_str().map(str::to_string));
        Ok(())
    }
    fn serialize_value<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), Never> {
        match self.key.take() {
            Some(key) => self.walker.nested(Segment::Field(&key), value),
            None => self.item(value),
        }
    }
    fn end(self) -> Result<(), Never> {
        Ok(())
    }
}

impl ser::SerializeStruct for Compound<'_, '_> {
    type Ok = ();
    type Error = Never;
    fn serialize_field<T: Serialize + ?Sized>(
        &mut self,
        key: &'static str,
        value: &T,
    ) -> Result<(), Never> {
        self.walker.nested(Segment::Field(key), value)
    }
    fn end(self) -> Result<(), Never> {
        Ok(())
    }
}

impl ser::SerializeStructVariant for Compound<'_, '_> {
    type Ok = ();
    type Error = Never;
    fn serialize_field<T: Serialize + ?Sized>(
        &mut self,
        key: &'static str,
        value: &T,
    ) -> Result<(), Never> {
        self.walker.nested(Segment::Field(key), value)
    }
    fn end(self) -> Result<(), Never> {
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(serde::Serialize)]
    struct Inner {
        x: f64,
        y: Option<f64>,
        z: Vec<f64>,
    }

    #[derive(serde::Serialize)]
    struct Outer {
        inner: Inner,
        pairs: Vec<(f64, f64)>,
        #[serde(flatten)]
        flat: Inner,
    }

    #[test]
    fn finds_every_non_finite_number_by_path() {
        let v = Outer {
            inner: Inner {
                x: f64::NAN,
                y: Some(f64::INFINITY),
                z: vec![1.0, f64::NEG_INFINITY],
            },
            pairs: vec![(0.0, f64::NAN)],
            flat: Inner {
                x: 2.0,
                y: None,
                z: vec![f64::NAN],
            },
        };
        let bad: Vec<String> = non_finite(&v).into_iter().map(|(p, _)| p).collect();
        assert_eq!(
            bad,
            ["inner.x", "inner.y", "inner.z[1]", "pairs[0][1]", "z[0]"]
        );
    }
}
