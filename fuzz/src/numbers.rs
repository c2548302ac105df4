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

/// Serializer methods for values that hold no number: they produce nothing.
macro_rules! nothing {
    ($($method:ident($($arg:ty),*);)*) => {$(
        fn $method(self, $(_: $arg),*) -> Result<(), Never> {
            Ok(())
        }
    )*};
}

/// Serializer methods that start walking a compound.
macro_rules! compound {
    ($($method:ident($($arg:ty),*) -> $kind:ident;)*) => {$(
        fn $method(self, $(_: $arg),*) -> Result<Self::$kind, Never> {
            Ok(Compound::new(self))
        }
    )*};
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

    nothing! {
        serialize_bool(bool);
        serialize_i8(i8);
        serialize_i16(i16);
        serialize_i32(i32);
        serialize_i64(i64);
        serialize_u8(u8);
        serialize_u16(u16);
        serialize_u32(u32);
        serialize_u64(u64);
        serialize_char(char);
        serialize_str(&str);
        serialize_bytes(&[u8]);
        serialize_none();
        serialize_unit();
        serialize_unit_struct(&'static str);
        serialize_unit_variant(&'static str, u32, &'static str);
    }

    fn serialize_f32(self, v: f32) -> Result<(), Never> {
        self.number(f64::from(v));
        Ok(())
    }
    fn serialize_f64(self, v: f64) -> Result<(), Never> {
        self.number(v);
        Ok(())
    }
    fn serialize_some<T: Serialize + ?Sized>(self, value: &T) -> Result<(), Never> {
        value.serialize(self)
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

    compound! {
        serialize_seq(Option<usize>) -> SerializeSeq;
        serialize_tuple(usize) -> SerializeTuple;
        serialize_tuple_struct(&'static str, usize) -> SerializeTupleStruct;
        serialize_tuple_variant(&'static str, u32, &'static str, usize) -> SerializeTupleVariant;
        serialize_map(Option<usize>) -> SerializeMap;
        serialize_struct(&'static str, usize) -> SerializeStruct;
        serialize_struct_variant(&'static str, u32, &'static str, usize) -> SerializeStructVariant;
    }
}

/// Sequences and tuples: each item is numbered.
macro_rules! numbered_items {
    ($($kind:ident::$method:ident),*) => {$(
        impl ser::$kind for Compound<'_, '_> {
            type Ok = ();
            type Error = Never;
            fn $method<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), Never> {
                self.item(value)
            }
            fn end(self) -> Result<(), Never> {
                Ok(())
            }
        }
    )*};
}

numbered_items!(
    SerializeSeq::serialize_element,
    SerializeTuple::serialize_element,
    SerializeTupleStruct::serialize_field,
    SerializeTupleVariant::serialize_field
);

/// Structs and struct variants: each field is named.
macro_rules! named_fields {
    ($($kind:ident),*) => {$(
        impl ser::$kind for Compound<'_, '_> {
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
    )*};
}

named_fields!(SerializeStruct, SerializeStructVariant);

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
