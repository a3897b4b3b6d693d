//! The `settling` field of an off-lattice scene: which method settles the fragments, with
//! its settings.
//!
//! The scene layer does not know the methods: each one lives in
//! `src/offlattice/settle/<method>` with its settings type (its parameters, their defaults
//! and their validation), and registers that type under its scene name in the registry of
//! methods (`offlattice::settle::registry`), which submits a [`SettingsEntry`] here. A scene
//! file writes the method as an enum variant, `Kinematic` or `Dynamics(friction: 0.5)`;
//! [`Settling`] reads and writes that form through the entry of the name, so a scene file
//! and a written `scene.ron` look as they would for a Rust enum of every method.

use super::{OffLatticeScene, SceneError};
use serde::de::{self, DeserializeSeed, EnumAccess, VariantAccess, Visitor};
use serde::{Deserialize, Deserializer, Serialize, Serializer};
use std::any::Any;
use std::fmt;
use std::sync::OnceLock;

/// What the scene layer asks of a method's settings. A method with parameters implements it
/// on its parameter struct; a method without any is a [`Unit`] of its name.
pub trait MethodSettings: SettingsObject + fmt::Debug + Send + Sync + 'static {
    /// The method's name: the variant a scene file writes.
    fn name(&self) -> &'static str;
    /// The parameters as a scene file writes them inside `Name(...)`; `None` for a method
    /// written as a bare name.
    fn params(&self) -> Option<&dyn erased_serde::Serialize> {
        None
    }
    /// Every value in its allowed range (errors name `settling.<Name>.<field>`).
    fn validate(&self) -> Result<(), SceneError> {
        Ok(())
    }
    /// Settings that leave fragments unsettled, in words, for `crumble check`.
    fn warnings(&self, _scene: &OffLatticeScene) -> Vec<String> {
        Vec::new()
    }
    /// The allowed range of one of its integer fields, in words, as [`Self::validate`]
    /// allows it: for RON's "Integer is out of bounds", which names no field.
    fn integer_allowed(&self, _field: &str) -> Option<String> {
        None
    }
    /// Whether the scene's `max_pivot_steps` caps this method's fragments (the kinematic
    /// rule and its variants turn in pivot steps; the dynamics has a step cap of its own).
    fn uses_pivot_steps(&self) -> bool {
        true
    }
}

/// The object plumbing of [`MethodSettings`] (clone, compare, downcast), implemented for
/// every settings type that is `Clone + PartialEq`.
pub trait SettingsObject {
    fn clone_box(&self) -> Box<dyn MethodSettings>;
    fn same_as(&self, other: &dyn MethodSettings) -> bool;
    fn as_any(&self) -> &dyn Any;
}

impl<T: MethodSettings + Clone + PartialEq> SettingsObject for T {
    fn clone_box(&self) -> Box<dyn MethodSettings> {
        Box::new(self.clone())
    }
    fn same_as(&self, other: &dyn MethodSettings) -> bool {
        other.as_any().downcast_ref::<T>() == Some(self)
    }
    fn as_any(&self) -> &dyn Any {
        self
    }
}

/// The settings of a method without parameters: its name alone (made only from a
/// registered entry, so that every `Settling` names a registered method).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Unit(&'static str);

impl MethodSettings for Unit {
    fn name(&self) -> &'static str {
        self.0
    }
}

/// Reads a method's parameters from the text inside `Name(...)`.
pub type ParseFn = fn(
    &mut dyn erased_serde::Deserializer<'_>,
) -> Result<Box<dyn MethodSettings>, erased_serde::Error>;

/// A method's entry in the scene format: its name, and for a method with parameters their
/// default and how they are read. Submitted by the registry of methods
/// (`offlattice::settle::registry`), one per method.
pub struct SettingsEntry {
    pub name: &'static str,
    kind: EntryKind,
}

enum EntryKind {
    /// Written as a bare name.
    Unit,
    /// Written as `Name(field: value, ...)`.
    Params {
        default: fn() -> Box<dyn MethodSettings>,
        parse: ParseFn,
    },
}

inventory::collect!(SettingsEntry);

fn default_params<T: MethodSettings + Default>() -> Box<dyn MethodSettings> {
    Box::new(T::default())
}

fn parse_params<T>(
    d: &mut dyn erased_serde::Deserializer<'_>,
) -> Result<Box<dyn MethodSettings>, erased_serde::Error>
where
    T: MethodSettings + for<'de> Deserialize<'de>,
{
    Ok(Box::new(erased_serde::deserialize::<T>(d)?))
}

impl SettingsEntry {
    /// The entry of a method with parameters `T` (their `Default` is the method's default).
    pub const fn with_params<T>(name: &'static str) -> Self
    where
        T: MethodSettings + Default + for<'de> Deserialize<'de>,
    {
        SettingsEntry {
            name,
            kind: EntryKind::Params {
                default: default_params::<T>,
                parse: parse_params::<T>,
            },
        }
    }

    /// The entry of a method without parameters.
    pub const fn unit(name: &'static str) -> Self {
        SettingsEntry {
            name,
            kind: EntryKind::Unit,
        }
    }

    fn settings(&self) -> Box<dyn MethodSettings> {
        match self.kind {
            EntryKind::Unit => Box::new(Unit(self.name)),
            EntryKind::Params { default, .. } => default(),
        }
    }
}

/// Every method the scene format knows: the default (the paper's rule) first, then the
/// others in the order of their names (the registry's submissions come in no fixed order).
pub fn method_names() -> &'static [&'static str] {
    static NAMES: OnceLock<Vec<&'static str>> = OnceLock::new();
    NAMES.get_or_init(|| {
        let mut v: Vec<&'static str> = inventory::iter::<SettingsEntry>
            .into_iter()
            .map(|e| e.name)
            .collect();
        v.sort_unstable_by_key(|n| (*n != DEFAULT_METHOD, *n));
        v
    })
}

/// The method an error inside a method's parameters names: RON's message of an error
/// there is put after `in `Name`: ` ([`ParamsSeed`]), and this reads the name back.
pub fn method_named_in(message: &str) -> Option<&str> {
    let (name, _) = message.strip_prefix("in `")?.split_once("`: ")?;
    Some(name)
}

fn in_method(name: &str, e: impl fmt::Display) -> String {
    format!("in `{name}`: {e}")
}

fn entry(name: &str) -> Option<&'static SettingsEntry> {
    inventory::iter::<SettingsEntry>
        .into_iter()
        .find(|e| e.name == name)
}

/// The settling method of an off-lattice scene, with its settings. Default: the paper's
/// rule with crumble's closed-form contact solvers (`Kinematic`).
pub struct Settling(Box<dyn MethodSettings>);

/// The name of the default method (the paper's rule).
pub const DEFAULT_METHOD: &str = "Kinematic";

impl Settling {
    /// A method with these settings.
    pub fn new(settings: impl MethodSettings) -> Self {
        Settling(Box::new(settings))
    }

    /// The registered method of this name at its default settings.
    pub fn named(name: &str) -> Option<Self> {
        entry(name).map(|e| Settling(e.settings()))
    }

    /// The method's name (the variant a scene file writes).
    pub fn name(&self) -> &'static str {
        self.0.name()
    }

    /// The settings as their own type, if they are of that type.
    pub fn get<T: MethodSettings>(&self) -> Option<&T> {
        self.0.as_any().downcast_ref::<T>()
    }

    /// The settings, as the scene layer sees them.
    pub fn settings(&self) -> &dyn MethodSettings {
        &*self.0
    }
}

impl Default for Settling {
    fn default() -> Self {
        Settling::named(DEFAULT_METHOD).expect("the default method is registered (tested)")
    }
}

impl Clone for Settling {
    fn clone(&self) -> Self {
        Settling(self.0.clone_box())
    }
}

impl PartialEq for Settling {
    fn eq(&self, other: &Self) -> bool {
        self.0.same_as(&*other.0)
    }
}

impl fmt::Debug for Settling {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.0.params() {
            None => f.write_str(self.name()),
            Some(_) => f.debug_tuple(self.name()).field(&self.0).finish(),
        }
    }
}

/// The enum name serde is told, as a derived enum of every method would be.
const ENUM: &str = "Settling";

impl Serialize for Settling {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        // The variant index is not written by RON or JSON (both name the variant).
        match self.0.params() {
            None => s.serialize_unit_variant(ENUM, 0, self.name()),
            Some(p) => s.serialize_newtype_variant(ENUM, 0, self.name(), p),
        }
    }
}

impl<'de> Deserialize<'de> for Settling {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_enum(ENUM, method_names(), SettlingVisitor)
    }
}

struct SettlingVisitor;

impl<'de> Visitor<'de> for SettlingVisitor {
    type Value = Settling;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "a settling method, one of {}", method_names().join(", "))
    }

    fn visit_enum<A: EnumAccess<'de>>(self, data: A) -> Result<Settling, A::Error> {
        let (VariantName(name), variant) = data.variant()?;
        let Some(e) = entry(&name) else {
            return Err(de::Error::unknown_variant(&name, method_names()));
        };
        match e.kind {
            EntryKind::Unit => {
                variant.unit_variant()?;
                Ok(Settling(e.settings()))
            }
            EntryKind::Params { parse, .. } => variant.newtype_variant_seed(ParamsSeed {
                name: e.name,
                parse,
            }),
        }
    }
}

/// A variant's name, read as an identifier (as a derived enum reads it, not as a string).
struct VariantName(String);

impl<'de> Deserialize<'de> for VariantName {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct Name;
        impl Visitor<'_> for Name {
            type Value = VariantName;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("the name of a settling method")
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<VariantName, E> {
                Ok(VariantName(v.to_string()))
            }
        }
        d.deserialize_identifier(Name)
    }
}

struct ParamsSeed {
    name: &'static str,
    parse: ParseFn,
}

impl<'de> DeserializeSeed<'de> for ParamsSeed {
    type Value = Settling;

    fn deserialize<D: Deserializer<'de>>(self, d: D) -> Result<Settling, D::Error> {
        // The parser's own errors (RON's "Unexpected field named `x`", with its position)
        // come back through the erased deserializer as their message; the method's name
        // is put in front, which the erasure took out of RON's message.
        let mut erased = <dyn erased_serde::Deserializer>::erase(d);
        (self.parse)(&mut erased)
            .map(Settling)
            .map_err(|e| de::Error::custom(in_method(self.name, e)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_registered_method_reads_back_under_its_own_name() {
        // A settings type whose `name` differs from its registry line would be written
        // under another name than it is read.
        for name in method_names() {
            let s = Settling::named(name).unwrap();
            assert_eq!(s.name(), *name);
        }
        assert_eq!(method_names()[0], DEFAULT_METHOD);
        assert_eq!(Settling::default().name(), DEFAULT_METHOD);
    }

    #[test]
    fn an_error_in_a_methods_parameters_names_the_method() {
        let e = ron::from_str::<Settling>("Dynamics((frction: 0.5))").unwrap_err();
        assert_eq!(
            method_named_in(&e.code.to_string()),
            Some("Dynamics"),
            "{e}"
        );
        assert_eq!(method_named_in("Expected float"), None);
    }
}
