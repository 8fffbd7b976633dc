//! Degrees of freedom for any set of nodal fields, interleaved per node.

/// A nodal unknown.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Field {
    Ux,
    Uy,
    /// Water pressure.
    Pw,
    /// Gas pressure.
    Pg,
    /// Phase field.
    D,
}

impl Field {
    pub fn name(self) -> &'static str {
        match self {
            Field::Ux => "ux",
            Field::Uy => "uy",
            Field::Pw => "pw",
            Field::Pg => "pg",
            Field::D => "d",
        }
    }
}

/// Node-major numbering: dof(node, field) = node · n_fields + offset(field).
#[derive(Clone, Debug)]
pub struct DofMap {
    fields: Vec<Field>,
    n_nodes: usize,
}

impl DofMap {
    pub fn new(n_nodes: usize, fields: &[Field]) -> Self {
        Self {
            fields: fields.to_vec(),
            n_nodes,
        }
    }
    pub fn fields(&self) -> &[Field] {
        &self.fields
    }
    pub fn n_fields(&self) -> usize {
        self.fields.len()
    }
    pub fn n_nodes(&self) -> usize {
        self.n_nodes
    }
    pub fn n_dofs(&self) -> usize {
        self.n_nodes * self.fields.len()
    }
    /// Position of a field within a node's block.
    pub fn offset(&self, f: Field) -> Option<usize> {
        self.fields.iter().position(|&g| g == f)
    }
    #[inline]
    pub fn dof(&self, node: usize, offset: usize) -> usize {
        node * self.fields.len() + offset
    }
    /// Global dofs of an element's nodes, local index = a · n_fields + offset.
    pub fn element_dofs(&self, nodes: &[usize], out: &mut [usize]) {
        let nf = self.fields.len();
        for (a, &n) in nodes.iter().enumerate() {
            for k in 0..nf {
                out[a * nf + k] = n * nf + k;
            }
        }
    }
    /// Field that a global dof belongs to.
    pub fn field_of(&self, dof: usize) -> Field {
        self.fields[dof % self.fields.len()]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interleaved_numbering() {
        let m = DofMap::new(5, &[Field::Ux, Field::Uy, Field::Pw]);
        assert_eq!(m.n_dofs(), 15);
        let p = m.offset(Field::Pw).unwrap();
        assert_eq!(m.dof(3, p), 11);
        assert_eq!(m.field_of(11), Field::Pw);
        let mut out = [0; 6];
        m.element_dofs(&[4, 1], &mut out);
        assert_eq!(out, [12, 13, 14, 3, 4, 5]);
        assert_eq!(m.offset(Field::D), None);
    }
}
