//! The schema's vocabulary: what a field is ([`Field`]: name, kind, unit, rule,
//! description), what values it takes ([`Kind`], [`Value`], [`Word`]), and the rules
//! ([`Rule`]). A section is declared once with the `section!` macro, which writes
//! its struct, its defaults and its field table from the same lines.

use crate::control::critic::DesignMatrix;
use crate::Vector6;

/// The shape and type of a field's value.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// One number.
    Float,
    /// One number per axis (a scalar means the same on every axis).
    Axis,
    /// One number per axis, or none: then a default derived from another field.
    OptionalAxis,
    /// A non-negative integer.
    Int,
    /// One of a fixed set of words.
    Word(&'static [&'static str]),
    /// The critic's 6 x 24 design matrix `B`.
    Matrix,
}

/// The rule a field's every number obeys (numbers are always finite).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Rule {
    /// Any finite number (or any word of its kind).
    Finite,
    /// `> 0`.
    Positive,
    /// `>= 0`.
    NonNegative,
    /// `>= min`, with its text.
    AtLeast {
        /// The bound.
        min: f64,
        /// The rule as it follows the field's name.
        text: &'static str,
    },
}

impl Rule {
    /// Whether `x` obeys the rule.
    #[inline]
    pub fn holds(self, x: f64) -> bool {
        x.is_finite()
            && match self {
                Rule::Finite => true,
                Rule::Positive => x > 0.0,
                Rule::NonNegative => x >= 0.0,
                Rule::AtLeast { min, .. } => x >= min,
            }
    }

    /// The rule as it follows the field's name: `"must be > 0"`.
    pub fn text(self) -> &'static str {
        match self {
            Rule::Finite => "must be finite",
            Rule::Positive => "must be > 0",
            Rule::NonNegative => "must be >= 0",
            Rule::AtLeast { text, .. } => text,
        }
    }
}

/// One field of the schema.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Field {
    /// Dotted path, as in the TOML layout: `friction.sigma0`.
    pub path: &'static str,
    /// Name inside its section: `sigma0`.
    pub name: &'static str,
    /// Shape and type.
    pub kind: Kind,
    /// SI unit (`""` when dimensionless).
    pub unit: &'static str,
    /// The rule its numbers obey.
    pub rule: Rule,
    /// One line on what it is.
    pub description: &'static str,
}

/// A field's value, read.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FieldRef<'a> {
    /// [`Kind::Float`].
    Float(f64),
    /// [`Kind::Axis`].
    Axis(&'a Vector6),
    /// [`Kind::OptionalAxis`].
    OptionalAxis(Option<&'a Vector6>),
    /// [`Kind::Int`].
    Int(u64),
    /// [`Kind::Word`].
    Word(&'static str),
    /// [`Kind::Matrix`].
    Matrix(&'a DesignMatrix),
}

/// A field's value, to write.
pub enum FieldMut<'a> {
    /// [`Kind::Float`].
    Float(&'a mut f64),
    /// [`Kind::Axis`].
    Axis(&'a mut Vector6),
    /// [`Kind::OptionalAxis`].
    OptionalAxis(&'a mut Option<Vector6>),
    /// [`Kind::Int`] held in 32 bits.
    U32(&'a mut u32),
    /// [`Kind::Int`] held in 64 bits.
    U64(&'a mut u64),
    /// [`Kind::Word`].
    Word(&'a mut dyn WordSlot),
    /// [`Kind::Matrix`].
    Matrix(&'a mut DesignMatrix),
}

/// A type a field can hold.
pub trait Value {
    /// Its kind in the schema.
    const KIND: Kind;
    /// Read it.
    fn read(&self) -> FieldRef<'_>;
    /// Write it.
    fn write(&mut self) -> FieldMut<'_>;
}

/// An enum spelled by words in the configuration (`"critic"`, `"as-printed"`).
pub trait Word: Copy + PartialEq + 'static {
    /// Every word with its value, in the documented order.
    const TABLE: &'static [(&'static str, Self)];
    /// The words alone.
    const WORDS: &'static [&'static str];
    /// The value's word.
    fn word(self) -> &'static str {
        Self::TABLE
            .iter()
            .find(|(_, v)| *v == self)
            .map_or("", |(w, _)| w)
    }
    /// The value of a word.
    fn from_word(word: &str) -> Option<Self> {
        Self::TABLE
            .iter()
            .find(|(w, _)| *w == word)
            .map(|(_, v)| *v)
    }
}

/// A word field behind a type-erased reference: its words, and setting it by word.
pub trait WordSlot {
    /// The words it takes.
    fn words(&self) -> &'static [&'static str];
    /// Set it from a word; false (and unchanged) if the word is not one of them.
    fn set(&mut self, word: &str) -> bool;
}

impl<T: Word> WordSlot for T {
    fn words(&self) -> &'static [&'static str] {
        T::WORDS
    }
    fn set(&mut self, word: &str) -> bool {
        T::from_word(word).map(|v| *self = v).is_some()
    }
}

macro_rules! value {
    ($ty:ty, $kind:ident, |$s:ident| $read:expr, $write:ident) => {
        impl Value for $ty {
            const KIND: Kind = Kind::$kind;
            fn read(&self) -> FieldRef<'_> {
                let $s = self;
                $read
            }
            fn write(&mut self) -> FieldMut<'_> {
                FieldMut::$write(self)
            }
        }
    };
}

value!(f64, Float, |s| FieldRef::Float(*s), Float);
value!(Vector6, Axis, |s| FieldRef::Axis(s), Axis);
value!(
    Option<Vector6>,
    OptionalAxis,
    |s| FieldRef::OptionalAxis(s.as_ref()),
    OptionalAxis
);
value!(u32, Int, |s| FieldRef::Int(u64::from(*s)), U32);
value!(u64, Int, |s| FieldRef::Int(*s), U64);
value!(DesignMatrix, Matrix, |s| FieldRef::Matrix(s), Matrix);

/// One `[section]` of the configuration, seen through the schema.
pub trait Section {
    /// Its name in the TOML layout.
    fn name(&self) -> &'static str;
    /// Its fields, in TOML order.
    fn fields(&self) -> &'static [Field];
    /// Read a field by name.
    fn get(&self, name: &str) -> Option<FieldRef<'_>>;
    /// Write a field by name.
    fn get_mut(&mut self, name: &str) -> Option<FieldMut<'_>>;
}

/// Declare a configuration section once: its struct (each field documented by its
/// description), its `Default` (the field's default) and its schema (unit, rule,
/// description).
macro_rules! section {
    (
        $(#[$meta:meta])*
        $Name:ident = $key:literal {
            $( $field:ident : $ty:ty = $default:expr ; $unit:literal, $rule:expr, $desc:literal )*
        }
    ) => {
        $(#[$meta])*
        #[derive(Debug, Clone, Copy, PartialEq)]
        #[allow(non_snake_case)]
        pub struct $Name {
            $( #[doc = $desc] pub $field: $ty, )*
        }

        impl Default for $Name {
            fn default() -> Self {
                $Name { $( $field: $default, )* }
            }
        }

        impl $Name {
            /// The section's fields, in TOML order.
            pub const FIELDS: &'static [$crate::config::schema::Field] = &[ $(
                $crate::config::schema::Field {
                    path: concat!($key, ".", stringify!($field)),
                    name: stringify!($field),
                    kind: <$ty as $crate::config::schema::Value>::KIND,
                    unit: $unit,
                    rule: $rule,
                    description: $desc,
                },
            )* ];
        }

        impl $crate::config::schema::Section for $Name {
            fn name(&self) -> &'static str {
                $key
            }
            fn fields(&self) -> &'static [$crate::config::schema::Field] {
                Self::FIELDS
            }
            fn get(&self, name: &str) -> Option<$crate::config::schema::FieldRef<'_>> {
                use $crate::config::schema::Value;
                match name {
                    $( stringify!($field) => Some(Value::read(&self.$field)), )*
                    _ => None,
                }
            }
            fn get_mut(&mut self, name: &str) -> Option<$crate::config::schema::FieldMut<'_>> {
                use $crate::config::schema::Value;
                match name {
                    $( stringify!($field) => Some(Value::write(&mut self.$field)), )*
                    _ => None,
                }
            }
        }
    };
}
pub(crate) use section;
