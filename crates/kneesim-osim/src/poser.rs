//! [`Poser`]: the frames of an OpenSim model posed at its coordinates' defaults.

use std::collections::HashMap;

use nalgebra::Isometry3;

use crate::{FrameKind, Joint, OsimError, OsimModel};

/// Longest chain of `PhysicalOffsetFrame`s between a frame and its body, and of joints
/// between a body and ground, that the import follows: 64. OpenSim models use one or two
/// offset frames per socket and a dozen joints from ground to a foot.
pub const MAX_OFFSET_CHAIN: usize = 64;

/// Poses frames of a model at its coordinates' default values.
pub(crate) struct Poser<'a> {
    pub(crate) model: &'a OsimModel,
    pub(crate) defaults: HashMap<String, f64>,
    /// For each body, the first joint (index, file order) whose child frame is on it.
    child_joint: HashMap<String, usize>,
    /// The error of the first joint whose child frame leads to no body, reported for a body
    /// that no joint reaches.
    child_error: Option<String>,
}

impl<'a> Poser<'a> {
    /// The poser of `model`: its coordinates' defaults and, once, the joint of each body
    /// (so a walk up the joint tree costs one look-up per joint, not a scan of every joint).
    pub(crate) fn new(model: &'a OsimModel) -> Self {
        let defaults = model
            .joints
            .iter()
            .flat_map(|j| j.coordinates.iter().cloned())
            .collect();
        let mut poser = Self {
            model,
            defaults,
            child_joint: HashMap::new(),
            child_error: None,
        };
        for (i, j) in model.joints.iter().enumerate() {
            match poser.on_body(&j.child_frame) {
                Ok((body, _)) => {
                    poser.child_joint.entry(body).or_insert(i);
                }
                Err(e) => {
                    poser.child_error.get_or_insert(e.detail());
                }
            }
        }
        poser
    }
}

impl Poser<'_> {
    pub(crate) fn err(&self, message: String) -> OsimError {
        OsimError::Model {
            path: self.model.path.clone(),
            message,
        }
    }

    /// The body (or ground) a frame is fixed to, and the frame's pose in it, through any
    /// chain of offset frames: a frame met twice is [`OsimError::FrameCycle`], a chain longer
    /// than [`MAX_OFFSET_CHAIN`] without a cycle [`OsimError::FrameChainTooDeep`] (the walk
    /// goes on past the limit only to tell the two apart; each frame is visited once).
    pub(crate) fn on_body(&self, frame: &str) -> Result<(String, Isometry3<f64>), OsimError> {
        let mut chain: Vec<&str> = Vec::new();
        let mut index: HashMap<&str, usize> = HashMap::new();
        let mut pose = Isometry3::identity();
        let mut current = frame;
        loop {
            match self.model.frames.get(current) {
                Some(FrameKind::Ground | FrameKind::Body) => {
                    if chain.len() > MAX_OFFSET_CHAIN {
                        return Err(OsimError::FrameChainTooDeep {
                            path: self.model.path.clone(),
                            frame: frame.to_string(),
                            body: current.to_string(),
                            depth: chain.len(),
                            limit: MAX_OFFSET_CHAIN,
                        });
                    }
                    return Ok((current.to_string(), pose));
                }
                Some(FrameKind::Offset { parent, offset }) => {
                    if let Some(&i) = index.get(current) {
                        let mut frames: Vec<String> =
                            chain[i..].iter().map(|c| c.to_string()).collect();
                        frames.push(current.to_string());
                        return Err(OsimError::FrameCycle {
                            path: self.model.path.clone(),
                            frames,
                        });
                    }
                    index.insert(current, chain.len());
                    chain.push(current);
                    pose = offset * pose;
                    current = parent;
                }
                None => {
                    return Err(self.err(format!(
                        "the frame `{current}` a socket names is not in the model (no ground, body or PhysicalOffsetFrame at that path)"
                    )));
                }
            }
        }
    }

    /// Ground pose of a frame at the default coordinates: up the joint tree from the frame's
    /// body to ground, through at most [`MAX_OFFSET_CHAIN`] joints.
    pub(crate) fn pose(&self, frame: &str) -> Result<Isometry3<f64>, OsimError> {
        let mut bodies: Vec<String> = Vec::new();
        let mut pose = Isometry3::identity();
        let mut current = frame.to_string();
        loop {
            let (body, in_body) = self.on_body(&current)?;
            pose = in_body * pose;
            if body == "/ground" {
                return Ok(pose);
            }
            if let Some(i) = bodies.iter().position(|b| *b == body) {
                let mut cycle = bodies[i..].to_vec();
                cycle.push(body);
                return Err(OsimError::JointTree {
                    path: self.model.path.clone(),
                    message: format!(
                        "the joints form a loop: each of the bodies {} is the child of a joint whose parent is on the next, so `{frame}` never reaches /ground: make one of those joints' parent a body on the way to /ground",
                        cycle.join(" → ")
                    ),
                });
            }
            bodies.push(body.clone());
            if bodies.len() > MAX_OFFSET_CHAIN {
                return Err(OsimError::JointTree {
                    path: self.model.path.clone(),
                    message: format!(
                        "`{frame}` is more than {MAX_OFFSET_CHAIN} joints from /ground (the import's limit; a leg has a dozen), or on a loop of joints longer than that (from `{}`): shorten the chain of joints",
                        bodies[0]
                    ),
                });
            }
            let joint = self.joint_of(&body)?;
            let (_, child_in_body) = self.on_body(&joint.child_frame)?;
            pose = joint.transform.pose(&self.defaults) * child_in_body.inverse() * pose;
            current = joint.parent_frame.clone();
        }
    }

    /// The joint whose child frame is on `body` (the first in file order).
    fn joint_of(&self, body: &str) -> Result<&Joint, OsimError> {
        if let Some(&i) = self.child_joint.get(body) {
            return Ok(&self.model.joints[i]);
        }
        Err(self.err(match &self.child_error {
            Some(e) => format!(
                "no joint has `{body}` as its child, so its pose is unknown; a joint's child frame leads to no body: {e}"
            ),
            None => format!(
                "no joint has `{body}` as its child, so its pose is unknown: connect it to the model"
            ),
        }))
    }
}
