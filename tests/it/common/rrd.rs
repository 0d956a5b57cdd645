//! Reading a saved `.rrd` back, message by message, as the tests that check recordings need.

use std::collections::{BTreeMap, BTreeSet};
use std::fs::File;
use std::io::BufReader;
use std::path::Path;

use rerun::StoreKind;
use rerun::external::re_log_encoding::DecoderApp;
use rerun::log::{Chunk, LogMsg};

/// One store of a file, with its chunks in file order.
pub struct RawStore {
    pub kind: StoreKind,
    pub application_id: String,
    pub chunks: Vec<Chunk>,
}

/// Everything in one `.rrd` file, decoded message by message (no store compaction).
pub struct RawFile {
    pub stores: BTreeMap<String, RawStore>,
    /// Blueprint ids named by blueprint activation commands.
    pub activated_blueprints: Vec<String>,
}

impl RawFile {
    pub fn read(path: &Path) -> Self {
        let file = File::open(path).unwrap_or_else(|e| panic!("open {}: {e}", path.display()));
        let decoder = DecoderApp::decode_eager(BufReader::new(file))
            .unwrap_or_else(|e| panic!("{} is not an RRD file: {e}", path.display()));
        let mut stores: BTreeMap<String, RawStore> = BTreeMap::new();
        let mut activated_blueprints = Vec::new();
        for msg in decoder {
            match msg.expect("a message decodes") {
                LogMsg::SetStoreInfo(info) => {
                    let id = &info.info.store_id;
                    stores.entry(format!("{id:?}")).or_insert_with(|| RawStore {
                        kind: id.kind(),
                        application_id: id.application_id().to_string(),
                        chunks: Vec::new(),
                    });
                }
                LogMsg::ArrowMsg(id, arrow) => {
                    let store = stores
                        .get_mut(&format!("{id:?}"))
                        .expect("data only after its store's info");
                    store
                        .chunks
                        .push(Chunk::from_arrow_msg(&arrow).expect("a chunk decodes"));
                }
                LogMsg::BlueprintActivationCommand(cmd) => {
                    activated_blueprints.push(format!("{:?}", cmd.blueprint_id));
                }
            }
        }
        Self {
            stores,
            activated_blueprints,
        }
    }

    pub fn stores_of(&self, kind: StoreKind) -> Vec<(&String, &RawStore)> {
        self.stores.iter().filter(|(_, s)| s.kind == kind).collect()
    }

    /// The single recording store (asserts there is exactly one).
    pub fn recording(&self) -> &RawStore {
        let recs = self.stores_of(StoreKind::Recording);
        assert_eq!(recs.len(), 1, "expected exactly one recording store");
        recs[0].1
    }
}

impl RawStore {
    pub fn entities(&self) -> BTreeSet<String> {
        self.chunks
            .iter()
            .map(|c| c.entity_path().to_string())
            .collect()
    }

    pub fn chunks_of<'a>(&'a self, entity: &'a str) -> impl Iterator<Item = &'a Chunk> + 'a {
        self.chunks
            .iter()
            .filter(move |c| c.entity_path().to_string() == entity)
    }

    /// Temporal rows logged to `entity` (summed over its chunks).
    pub fn temporal_rows(&self, entity: &str) -> usize {
        self.chunks_of(entity)
            .filter(|c| !c.is_static())
            .map(Chunk::num_rows)
            .sum()
    }
}

pub fn has_component(chunk: &Chunk, prefix: &str) -> bool {
    chunk
        .components_identifiers()
        .any(|c| c.as_str().starts_with(prefix))
}

/// Every string of a text component (e.g. `TextDocument:text`) of `chunk`, row by row.
pub fn texts(chunk: &Chunk, component: &str) -> Vec<String> {
    use rerun::external::arrow::array::{Array, AsArray};
    let Some((list, _)) = chunk
        .components()
        .list_arrays()
        .zip(chunk.components_identifiers())
        .find(|(_, id)| id.as_str() == component)
    else {
        return Vec::new();
    };
    let mut out = Vec::new();
    for i in 0..list.len() {
        let cell = list.value(i);
        let strings = cell.as_string::<i32>();
        out.extend((0..strings.len()).map(|k| strings.value(k).to_string()));
    }
    out
}

/// Every position of `chunk`'s `component` (`Points2D:positions`, `Points3D:positions`), row
/// after row, as `D` coordinates.
pub fn positions<const D: usize>(chunk: &Chunk, component: &str) -> Vec<[f32; D]> {
    use rerun::external::arrow::array::{Array, AsArray};
    use rerun::external::arrow::datatypes::Float32Type;
    let Some((list, _)) = chunk
        .components()
        .list_arrays()
        .zip(chunk.components_identifiers())
        .find(|(_, id)| id.as_str() == component)
    else {
        return Vec::new();
    };
    let mut out = Vec::new();
    for i in (0..list.len()).filter(|i| !list.is_null(*i)) {
        let cell = list.value(i);
        let points = cell.as_fixed_size_list();
        for k in 0..points.len() {
            let p = points.value(k);
            let v = p.as_primitive::<Float32Type>();
            out.push(std::array::from_fn(|d| v.value(d)));
        }
    }
    out
}

/// Every 2D position of `chunk`'s `Points2D:positions`, row after row.
pub fn positions_2d(chunk: &Chunk) -> Vec<[f32; 2]> {
    positions(chunk, "Points2D:positions")
}
