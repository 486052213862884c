//! The enumerated parameters (FMI `Enumeration` types; the CLI takes the item names).

use serde::{Deserialize, Serialize};

/// An enumerated parameter: its items' names, in the order of their FMI values (1-based there).
pub trait Choice: Sized + Copy + PartialEq + 'static {
    /// Name of the enumeration type, e.g. `Side` (used in messages and the model description).
    const TYPE_NAME: &'static str;
    /// Every item, in declaration order.
    const ALL: &'static [Self];
    /// The item's name as written by users (`--set side=left`, TOML, JSON).
    fn name(self) -> &'static str;
    /// One line describing the item, for `hipwear describe` and the model description.
    fn description(self) -> &'static str;

    /// Zero-based position of the item in [`Choice::ALL`].
    fn index(self) -> usize {
        Self::ALL
            .iter()
            .position(|c| *c == self)
            .expect("every item is listed in ALL")
    }

    /// The item with this zero-based position, if any.
    fn from_index(index: usize) -> Option<Self> {
        Self::ALL.get(index).copied()
    }

    /// The item with this name, if any (exact, case-sensitive match).
    fn from_name(name: &str) -> Option<Self> {
        Self::ALL.iter().copied().find(|c| c.name() == name)
    }

    /// The item names joined by ", ", for error messages.
    fn names() -> String {
        Self::ALL.iter().map(|c| c.name()).collect::<Vec<_>>().join(", ")
    }
}

macro_rules! choice {
    ($(#[$meta:meta])* $ty:ident { $($(#[$vmeta:meta])* $variant:ident = $name:literal : $desc:literal),+ $(,)? }) => {
        $(#[$meta])*
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
        pub enum $ty {
            $($(#[$vmeta])* #[serde(rename = $name)] $variant),+
        }

        impl Choice for $ty {
            const TYPE_NAME: &'static str = stringify!($ty);
            const ALL: &'static [Self] = &[$($ty::$variant),+];
            fn name(self) -> &'static str {
                match self { $($ty::$variant => $name),+ }
            }
            fn description(self) -> &'static str {
                match self { $($ty::$variant => $desc),+ }
            }
        }

        impl std::fmt::Display for $ty {
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str(self.name())
            }
        }
    };
}

choice!(
    /// Which hip is modelled (docs/model.md section 1): a left hip is mirrored (Z -> -Z) into a right one.
    Side {
        /// Right hip: inputs used as given.
        Right = "right": "right hip: inputs used as given",
        /// Left hip: pelvis-frame vectors mirrored Z -> -Z in and out.
        Left = "left": "left hip: vectors mirrored Z -> -Z in and out, angles unchanged",
    }
);

choice!(
    /// Sign convention of the load input (docs/model.md section 1).
    LoadConvention {
        /// The physiological load F_f of Eq. 35, pushing the head into the cup.
        Drive = "drive": "the load F_f of Eq. 35 pushing the head into the cup",
        /// The force of the pelvis on the femur (OrthoLoad, OpenSim JointReaction): F_f = -F.
        JointReaction = "joint_reaction": "force of the pelvis on the femur; F_f = -input",
    }
);

choice!(
    /// Frame in which the load vector is expressed (docs/model.md section 1).
    LoadFrame {
        /// Pelvis frame (X anterior, Y superior, Z lateral right).
        Pelvis = "pelvis": "pelvis frame: X anterior, Y superior, Z lateral",
        /// OpenSim femur frame, rotated into the pelvis frame with R = Rz(flex) Rx(add) Ry(rot).
        Femur = "femur": "femur frame, rotated into the pelvis frame by the hip angles",
    }
);

choice!(
    /// Where the loads and angles come from.
    InputSource {
        /// The host's inputs (FMU) or a gait file (CLI).
        Host = "host": "inputs set by the host (FMU) or read from a gait file (CLI)",
        /// The builtin walking cycle of docs/model.md section 9.
        BuiltinWalking = "builtin_walking": "the builtin walking cycle (docs/model.md section 9)",
    }
);

choice!(
    /// How the head starts (docs/model.md section 3).
    InitialState {
        /// Static equilibrium under the first load plus gravity, at rest.
        Equilibrium = "equilibrium": "static equilibrium under the first load plus gravity, at rest",
        /// Centred in the cup at rest: the paper's start, with an impact transient.
        Centred = "centred": "centred in the cup at rest (the paper's start, impact transient)",
    }
);

choice!(
    /// Wear factor law (docs/model.md section 5).
    WearLaw {
        /// Kang et al. 2008, Eq. 32: k = 3.28e-7 ln(CS) + 1.62e-6 mm^3/(N m).
        Kang2008 = "kang2008": "Eq. 32: k = 3.28e-7 ln CS + 1.62e-6 mm^3/(N m)",
        /// Kang et al. 2009, Eq. 33: k = exp(-13.1 + 0.19 ln CS - 0.29 p_mean \[MPa\]).
        Kang2009 = "kang2009": "Eq. 33: k = exp(-13.1 + 0.19 ln CS - 0.29 p_mean/MPa) mm^3/(N m)",
        /// A constant wear factor, `constant_wear_factor`.
        Constant = "constant": "the constant wear factor constant_wear_factor",
    }
);

choice!(
    /// How sliding distance is attributed to elements (docs/model.md section 5).
    SlidingModel {
        /// Each element slides with the head's own surface velocity at that element.
        Kinematic = "kinematic": "each element gets the slip of the head surface at that element",
        /// The paper's Eqs. 24-25: every element in contact gets the contact centre's slip.
        ContactPath = "contact_path": "every element in contact gets the contact centre's slip (Eqs. 24-25)",
    }
);

choice!(
    /// Where the cross-shear ratio is evaluated (docs/model.md section 5).
    CrossShearModel {
        /// Each element's own CS from its orientation tensor.
        Element = "element": "each element's own CS from its orientation tensor",
        /// One CS from the contact path for all elements (the paper).
        Global = "global": "one CS from the contact path for every element (the paper)",
    }
);
