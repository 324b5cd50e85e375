//! CSV rows with booleans written as `1`/`0` (`inside`, `peak`,
//! `disconnected_branch` came out as `true`/`false`, which spreadsheets and numpy
//! read as text). JSON keeps its booleans: only [`write_csv`](crate::output::write_csv)
//! wraps its rows in [`Row01`].
//!
//! A serde adaptor: the row's struct fields are serialized through a serializer that
//! forwards everything to the CSV writer's, except `bool`, which becomes a `u8`.

use serde::ser::{Serialize, SerializeStruct, SerializeTuple, Serializer};

/// A row whose boolean fields serialize as 1/0.
pub struct Row01<'a, T: ?Sized>(pub &'a T);

impl<T: Serialize + ?Sized> Serialize for Row01<'_, T> {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        self.0.serialize(Rows(serializer))
    }
}

/// A value (a field) whose booleans serialize as 1/0.
struct Value01<'a, T: ?Sized>(&'a T);

impl<T: Serialize + ?Sized> Serialize for Value01<'_, T> {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        self.0.serialize(Rows(serializer))
    }
}

/// Forwards the `Serializer` methods that need no change to the wrapped serializer.
macro_rules! forward {
    ($($method:ident($($arg:ident: $ty:ty),*) -> $ret:ty;)*) => {
        $(fn $method(self, $($arg: $ty),*) -> Result<$ret, Self::Error> {
            self.0.$method($($arg),*)
        })*
    };
}

macro_rules! forward_all_but_bool_struct_some {
    () => {
        forward! {
            serialize_i8(v: i8) -> S::Ok;
            serialize_i16(v: i16) -> S::Ok;
            serialize_i32(v: i32) -> S::Ok;
            serialize_i64(v: i64) -> S::Ok;
            serialize_u8(v: u8) -> S::Ok;
            serialize_u16(v: u16) -> S::Ok;
            serialize_u32(v: u32) -> S::Ok;
            serialize_u64(v: u64) -> S::Ok;
            serialize_f32(v: f32) -> S::Ok;
            serialize_f64(v: f64) -> S::Ok;
            serialize_char(v: char) -> S::Ok;
            serialize_str(v: &str) -> S::Ok;
            serialize_bytes(v: &[u8]) -> S::Ok;
            serialize_none() -> S::Ok;
            serialize_unit() -> S::Ok;
            serialize_unit_struct(name: &'static str) -> S::Ok;
            serialize_unit_variant(name: &'static str, index: u32, variant: &'static str) -> S::Ok;
            serialize_seq(len: Option<usize>) -> S::SerializeSeq;
            serialize_tuple_struct(name: &'static str, len: usize) -> S::SerializeTupleStruct;
            serialize_tuple_variant(name: &'static str, index: u32, variant: &'static str, len: usize) -> S::SerializeTupleVariant;
            serialize_map(len: Option<usize>) -> S::SerializeMap;
            serialize_struct_variant(name: &'static str, index: u32, variant: &'static str, len: usize) -> S::SerializeStructVariant;
        }
        fn serialize_newtype_struct<T: Serialize + ?Sized>(
            self,
            name: &'static str,
            value: &T,
        ) -> Result<S::Ok, S::Error> {
            self.0.serialize_newtype_struct(name, &Value01(value))
        }
        fn serialize_newtype_variant<T: Serialize + ?Sized>(
            self,
            name: &'static str,
            index: u32,
            variant: &'static str,
            value: &T,
        ) -> Result<S::Ok, S::Error> {
            self.0
                .serialize_newtype_variant(name, index, variant, &Value01(value))
        }
    };
}

/// A serializer that writes `bool` as `u8` and passes every struct field, tuple
/// element and option content through itself again (rows and their values alike).
struct Rows<S>(S);
/// The fields of a row.
struct Fields<S>(S);
/// The elements of a tuple row (`(label, row)` of a labelled CSV).
struct Elements<S>(S);

impl<S: SerializeTuple> SerializeTuple for Elements<S> {
    type Ok = S::Ok;
    type Error = S::Error;
    fn serialize_element<T: Serialize + ?Sized>(&mut self, value: &T) -> Result<(), S::Error> {
        self.0.serialize_element(&Value01(value))
    }
    fn end(self) -> Result<S::Ok, S::Error> {
        self.0.end()
    }
}

impl<S: SerializeStruct> SerializeStruct for Fields<S> {
    type Ok = S::Ok;
    type Error = S::Error;
    fn serialize_field<T: Serialize + ?Sized>(
        &mut self,
        key: &'static str,
        value: &T,
    ) -> Result<(), S::Error> {
        self.0.serialize_field(key, &Value01(value))
    }
    fn end(self) -> Result<S::Ok, S::Error> {
        self.0.end()
    }
}

impl<S: Serializer> Serializer for Rows<S> {
    type Ok = S::Ok;
    type Error = S::Error;
    type SerializeSeq = S::SerializeSeq;
    type SerializeTuple = Elements<S::SerializeTuple>;
    type SerializeTupleStruct = S::SerializeTupleStruct;
    type SerializeTupleVariant = S::SerializeTupleVariant;
    type SerializeMap = S::SerializeMap;
    type SerializeStruct = Fields<S::SerializeStruct>;
    type SerializeStructVariant = S::SerializeStructVariant;
    forward_all_but_bool_struct_some!();
    fn serialize_bool(self, v: bool) -> Result<S::Ok, S::Error> {
        self.0.serialize_u8(u8::from(v))
    }
    fn serialize_some<T: Serialize + ?Sized>(self, value: &T) -> Result<S::Ok, S::Error> {
        self.0.serialize_some(&Value01(value))
    }
    fn serialize_struct(
        self,
        name: &'static str,
        len: usize,
    ) -> Result<Self::SerializeStruct, S::Error> {
        Ok(Fields(self.0.serialize_struct(name, len)?))
    }
    fn serialize_tuple(self, len: usize) -> Result<Self::SerializeTuple, S::Error> {
        Ok(Elements(self.0.serialize_tuple(len)?))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(serde::Serialize)]
    struct R {
        x: f64,
        inside: bool,
        peak: Option<bool>,
        label: &'static str,
    }

    #[test]
    fn booleans_become_1_and_0_and_the_rest_is_unchanged() {
        let mut w = csv::Writer::from_writer(Vec::new());
        for r in [
            R {
                x: 0.1,
                inside: true,
                peak: None,
                label: "true",
            },
            R {
                x: -12.5,
                inside: false,
                peak: Some(true),
                label: "a,b",
            },
        ] {
            w.serialize(Row01(&r)).unwrap();
        }
        let text = String::from_utf8(w.into_inner().unwrap()).unwrap();
        // a text field that reads "true" stays text
        assert_eq!(
            text,
            "x,inside,peak,label\n0.1,1,,true\n-12.5,0,1,\"a,b\"\n"
        );
        // labelled rows: (label, row) tuples
        let mut w = csv::WriterBuilder::new()
            .has_headers(false)
            .from_writer(Vec::new());
        let r = R {
            x: 1.0,
            inside: true,
            peak: Some(false),
            label: "x",
        };
        w.serialize(Row01(&("run 1", &r))).unwrap();
        let text = String::from_utf8(w.into_inner().unwrap()).unwrap();
        assert_eq!(text, "run 1,1.0,1,0,x\n");
    }
}
