// Column renderer, vertex stage (thesis 4.2.2): a pass-through. One GL_POINT per screen column; the
// column index is the vertex id, so no vertex buffer is needed.
flat out int vColumn;

void main()
{
    vColumn = gl_VertexID;
    gl_Position = vec4(0.0, 0.0, 0.0, 1.0);
}
