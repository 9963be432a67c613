//! Every number finite: a serde Serializer that walks the whole scene and stops at the first
//! non-finite number with its dotted field path, so fields added to the schema later are covered.

use std::fmt;

use serde::Serialize;
use serde::ser;

use super::load::FILE_FIELD;
use super::schema::Scene;
use super::validate::FieldError;

/// The first non-finite number in the scene, if any.
pub(super) fn check_finite(s: &Scene) -> Result<(), FieldError> {
    let mut walker = FiniteWalker { parts: Vec::new() };
    match s.serialize(&mut walker) {
        Ok(()) => Ok(()),
        Err(Stop(Some(e))) => Err(e),
        // The walker only stops for a non-finite number; anything else is not a finiteness problem.
        Err(Stop(None)) => Ok(()),
    }
}

enum Part {
    Field(&'static str),
    /// Index of the element being serialized (`usize::MAX` before the first).
    Index(usize),
}

struct FiniteWalker {
    parts: Vec<Part>,
}

impl FiniteWalker {
    fn number(&self, v: f64) -> Result<(), Stop> {
        if v.is_finite() {
            return Ok(());
        }
        // The field path is the dotted struct fields; the element indices after the last field
        // go into the message.
        let last_field = self
            .parts
            .iter()
            .rposition(|p| matches!(p, Part::Field(_)))
            .map_or(0, |i| i + 1);
        // An index between two fields is an element of a list of structs (a surface region):
        // it stays in the path, `surface.regions[1].x_m`, so the error names the element.
        let mut field = String::new();
        for p in &self.parts[..last_field] {
            match p {
                Part::Field(f) => {
                    if !field.is_empty() {
                        field.push('.');
                    }
                    field.push_str(f);
                }
                Part::Index(k) => field.push_str(&format!("[{k}]")),
            }
        }
        let mut at = String::new();
        for p in &self.parts[last_field..] {
            if let Part::Index(k) = p {
                if at.is_empty() {
                    at.push_str(&format!("[{k}]"));
                } else {
                    at.push_str(&format!(".{k}"));
                }
            }
        }
        let message = if at.is_empty() {
            format!("{v} is not a finite number")
        } else {
            format!("element {at} = {v} is not a finite number")
        };
        Err(Stop(Some(FieldError::new(
            if field.is_empty() { FILE_FIELD } else { &field },
            message,
            "a finite number",
        ))))
    }

    fn begin_elements(&mut self) {
        self.parts.push(Part::Index(usize::MAX));
    }

    fn next_element(&mut self) {
        if let Some(Part::Index(k)) = self.parts.last_mut() {
            *k = k.wrapping_add(1);
        }
    }

    fn end_elements(&mut self) {
        self.parts.pop();
    }

    fn field<T: ?Sized + Serialize>(&mut self, key: &'static str, value: &T) -> Result<(), Stop> {
        self.parts.push(Part::Field(key));
        let r = value.serialize(&mut *self);
        self.parts.pop();
        r
    }
}

#[derive(Debug)]
struct Stop(Option<FieldError>);

impl fmt::Display for Stop {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.0 {
            Some(e) => e.fmt(f),
            None => f.write_str("stopped"),
        }
    }
}

impl std::error::Error for Stop {}

impl ser::Error for Stop {
    fn custom<T: fmt::Display>(_msg: T) -> Self {
        Stop(None)
    }
}

/// Serializer methods for values that hold no `f64`: nothing to check.
macro_rules! passes {
    ($($method:ident : $ty:ty),* $(,)?) => {$(
        fn $method(self, _: $ty) -> Result<(), Stop> {
            Ok(())
        }
    )*};
}

impl ser::Serializer for &mut FiniteWalker {
    type Ok = ();
    type Error = Stop;
    type SerializeSeq = Self;
    type SerializeTuple = Self;
    type SerializeTupleStruct = Self;
    type SerializeTupleVariant = Self;
    type SerializeMap = Self;
    type SerializeStruct = Self;
    type SerializeStructVariant = Self;

    // Only floats can be non-finite: every other scalar passes.
    passes!(
        serialize_bool: bool,
        serialize_i8: i8,
        serialize_i16: i16,
        serialize_i32: i32,
        serialize_i64: i64,
        serialize_u8: u8,
        serialize_u16: u16,
        serialize_u32: u32,
        serialize_u64: u64,
        serialize_char: char,
        serialize_str: &str,
        serialize_bytes: &[u8],
    );
    fn serialize_f32(self, v: f32) -> Result<(), Stop> {
        self.number(f64::from(v))
    }
    fn serialize_f64(self, v: f64) -> Result<(), Stop> {
        self.number(v)
    }
    fn serialize_none(self) -> Result<(), Stop> {
        Ok(())
    }
    fn serialize_some<T: ?Sized + Serialize>(self, value: &T) -> Result<(), Stop> {
        value.serialize(self)
    }
    fn serialize_unit(self) -> Result<(), Stop> {
        Ok(())
    }
    fn serialize_unit_struct(self, _: &'static str) -> Result<(), Stop> {
        Ok(())
    }
    fn serialize_unit_variant(self, _: &'static str, _: u32, _: &'static str) -> Result<(), Stop> {
        Ok(())
    }
    fn serialize_newtype_struct<T: ?Sized + Serialize>(
        self,
        _: &'static str,
        value: &T,
    ) -> Result<(), Stop> {
        value.serialize(self)
    }
    fn serialize_newtype_variant<T: ?Sized + Serialize>(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        value: &T,
    ) -> Result<(), Stop> {
        value.serialize(self)
    }
    fn serialize_seq(self, _: Option<usize>) -> Result<Self, Stop> {
        self.begin_elements();
        Ok(self)
    }
    fn serialize_tuple(self, _: usize) -> Result<Self, Stop> {
        self.begin_elements();
        Ok(self)
    }
    fn serialize_tuple_struct(self, _: &'static str, _: usize) -> Result<Self, Stop> {
        self.begin_elements();
        Ok(self)
    }
    fn serialize_tuple_variant(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: usize,
    ) -> Result<Self, Stop> {
        self.begin_elements();
        Ok(self)
    }
    fn serialize_map(self, _: Option<usize>) -> Result<Self, Stop> {
        self.begin_elements();
        Ok(self)
    }
    fn serialize_struct(self, _: &'static str, _: usize) -> Result<Self, Stop> {
        Ok(self)
    }
    fn serialize_struct_variant(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        _: usize,
    ) -> Result<Self, Stop> {
        Ok(self)
    }
}

/// The element-wise compounds (sequences and tuples): each element gets the next index.
macro_rules! elements {
    ($($trait:ident :: $method:ident),* $(,)?) => {$(
        impl ser::$trait for &mut FiniteWalker {
            type Ok = ();
            type Error = Stop;
            fn $method<T: ?Sized + Serialize>(&mut self, value: &T) -> Result<(), Stop> {
                self.next_element();
                value.serialize(&mut **self)
            }
            fn end(self) -> Result<(), Stop> {
                self.end_elements();
                Ok(())
            }
        }
    )*};
}

elements!(
    SerializeSeq::serialize_element,
    SerializeTuple::serialize_element,
    SerializeTupleStruct::serialize_field,
    SerializeTupleVariant::serialize_field,
);

impl ser::SerializeMap for &mut FiniteWalker {
    type Ok = ();
    type Error = Stop;
    fn serialize_key<T: ?Sized + Serialize>(&mut self, _key: &T) -> Result<(), Stop> {
        self.next_element();
        Ok(())
    }
    fn serialize_value<T: ?Sized + Serialize>(&mut self, value: &T) -> Result<(), Stop> {
        value.serialize(&mut **self)
    }
    fn end(self) -> Result<(), Stop> {
        self.end_elements();
        Ok(())
    }
}

/// The named-field compounds (structs and struct variants): each field extends the path.
macro_rules! fields {
    ($($trait:ident),* $(,)?) => {$(
        impl ser::$trait for &mut FiniteWalker {
            type Ok = ();
            type Error = Stop;
            fn serialize_field<T: ?Sized + Serialize>(
                &mut self,
                key: &'static str,
                value: &T,
            ) -> Result<(), Stop> {
                self.field(key, value)
            }
            fn end(self) -> Result<(), Stop> {
                Ok(())
            }
        }
    )*};
}

fields!(SerializeStruct, SerializeStructVariant);
