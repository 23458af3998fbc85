from google.protobuf.internal import containers as _containers
from google.protobuf.internal import enum_type_wrapper as _enum_type_wrapper
from google.protobuf import descriptor as _descriptor
from google.protobuf import message as _message
from typing import ClassVar as _ClassVar, Iterable as _Iterable, Mapping as _Mapping, Optional as _Optional, Union as _Union

ATTRIBUTE_MODE_DROP: AttributeMode
ATTRIBUTE_MODE_KEEP: AttributeMode
ATTRIBUTE_MODE_UNSPECIFIED: AttributeMode
DESCRIPTOR: _descriptor.FileDescriptor
MESH_FORMAT_DRACO: MeshFormat
MESH_FORMAT_GLB: MeshFormat
MESH_FORMAT_GMSH: MeshFormat
MESH_FORMAT_OBJ: MeshFormat
MESH_FORMAT_OFF: MeshFormat
MESH_FORMAT_PLY: MeshFormat
MESH_FORMAT_STL: MeshFormat
MESH_FORMAT_UNSPECIFIED: MeshFormat
MESH_FORMAT_VTU: MeshFormat
PROJECTION_LINEAR: Projection
PROJECTION_NONE: Projection
PROJECTION_UNSPECIFIED: Projection
PROJECTION_WALF: Projection
PROJECTION_WALTON: Projection
REFERENCE_SURFACE_INPUT: ReferenceSurface
REFERENCE_SURFACE_ITERATION: ReferenceSurface
REFERENCE_SURFACE_UNSPECIFIED: ReferenceSurface
REFINE_ORDER_CUBIC: RefineOrder
REFINE_ORDER_NONE: RefineOrder
REFINE_ORDER_QUADRATIC: RefineOrder
REPAIR_MODE_OFF: RepairMode
REPAIR_MODE_ON: RepairMode
REPAIR_MODE_UNSPECIFIED: RepairMode

class Accepted(_message.Message):
    __slots__ = ["job_id", "queue_position"]
    JOB_ID_FIELD_NUMBER: _ClassVar[int]
    QUEUE_POSITION_FIELD_NUMBER: _ClassVar[int]
    job_id: str
    queue_position: int
    def __init__(self, job_id: _Optional[str] = ..., queue_position: _Optional[int] = ...) -> None: ...

class EvolveMetrics(_message.Message):
    __slots__ = ["area", "min_edge", "radius_err", "time", "volume"]
    AREA_FIELD_NUMBER: _ClassVar[int]
    MIN_EDGE_FIELD_NUMBER: _ClassVar[int]
    RADIUS_ERR_FIELD_NUMBER: _ClassVar[int]
    TIME_FIELD_NUMBER: _ClassVar[int]
    VOLUME_FIELD_NUMBER: _ClassVar[int]
    area: float
    min_edge: float
    radius_err: float
    time: float
    volume: float
    def __init__(self, time: _Optional[float] = ..., volume: _Optional[float] = ..., area: _Optional[float] = ..., min_edge: _Optional[float] = ..., radius_err: _Optional[float] = ...) -> None: ...

class GetServerInfoRequest(_message.Message):
    __slots__ = []
    def __init__(self) -> None: ...

class IterationMetrics(_message.Message):
    __slots__ = ["dist_to_input_max", "dist_to_input_rms", "elapsed_s", "energy", "evolve", "faces", "faceted_dist_max", "feature_edges", "folded", "iteration", "max_angle_deg", "max_displacement", "min_angle_deg", "ref", "repaired", "self_intersections", "stage", "valence_max", "valence_min", "vertices"]
    DIST_TO_INPUT_MAX_FIELD_NUMBER: _ClassVar[int]
    DIST_TO_INPUT_RMS_FIELD_NUMBER: _ClassVar[int]
    ELAPSED_S_FIELD_NUMBER: _ClassVar[int]
    ENERGY_FIELD_NUMBER: _ClassVar[int]
    EVOLVE_FIELD_NUMBER: _ClassVar[int]
    FACES_FIELD_NUMBER: _ClassVar[int]
    FACETED_DIST_MAX_FIELD_NUMBER: _ClassVar[int]
    FEATURE_EDGES_FIELD_NUMBER: _ClassVar[int]
    FOLDED_FIELD_NUMBER: _ClassVar[int]
    ITERATION_FIELD_NUMBER: _ClassVar[int]
    MAX_ANGLE_DEG_FIELD_NUMBER: _ClassVar[int]
    MAX_DISPLACEMENT_FIELD_NUMBER: _ClassVar[int]
    MIN_ANGLE_DEG_FIELD_NUMBER: _ClassVar[int]
    REF_FIELD_NUMBER: _ClassVar[int]
    REPAIRED_FIELD_NUMBER: _ClassVar[int]
    SELF_INTERSECTIONS_FIELD_NUMBER: _ClassVar[int]
    STAGE_FIELD_NUMBER: _ClassVar[int]
    VALENCE_MAX_FIELD_NUMBER: _ClassVar[int]
    VALENCE_MIN_FIELD_NUMBER: _ClassVar[int]
    VERTICES_FIELD_NUMBER: _ClassVar[int]
    dist_to_input_max: float
    dist_to_input_rms: float
    elapsed_s: float
    energy: float
    evolve: EvolveMetrics
    faces: int
    faceted_dist_max: float
    feature_edges: int
    folded: int
    iteration: int
    max_angle_deg: float
    max_displacement: float
    min_angle_deg: float
    ref: ReferenceMetrics
    repaired: int
    self_intersections: int
    stage: str
    valence_max: int
    valence_min: int
    vertices: int
    def __init__(self, stage: _Optional[str] = ..., iteration: _Optional[int] = ..., vertices: _Optional[int] = ..., faces: _Optional[int] = ..., min_angle_deg: _Optional[float] = ..., max_angle_deg: _Optional[float] = ..., valence_min: _Optional[int] = ..., valence_max: _Optional[int] = ..., folded: _Optional[int] = ..., energy: _Optional[float] = ..., max_displacement: _Optional[float] = ..., dist_to_input_max: _Optional[float] = ..., dist_to_input_rms: _Optional[float] = ..., elapsed_s: _Optional[float] = ..., ref: _Optional[_Union[ReferenceMetrics, _Mapping]] = ..., evolve: _Optional[_Union[EvolveMetrics, _Mapping]] = ..., repaired: _Optional[int] = ..., feature_edges: _Optional[int] = ..., faceted_dist_max: _Optional[float] = ..., self_intersections: _Optional[int] = ...) -> None: ...

class JobOptions(_message.Message):
    __slots__ = ["adapt", "adapt_every", "attributes", "degree", "evolve_dt", "evolve_time", "feature_angle_deg", "feature_edges", "gradation", "guard_intersections", "max_edge", "min_edge", "optimize_iterations", "projection", "reference", "refine", "repair", "surface", "target_edge", "target_edge_rel", "tip_defect_deg", "tolerance", "tolerance_rel", "untangle"]
    ADAPT_EVERY_FIELD_NUMBER: _ClassVar[int]
    ADAPT_FIELD_NUMBER: _ClassVar[int]
    ATTRIBUTES_FIELD_NUMBER: _ClassVar[int]
    DEGREE_FIELD_NUMBER: _ClassVar[int]
    EVOLVE_DT_FIELD_NUMBER: _ClassVar[int]
    EVOLVE_TIME_FIELD_NUMBER: _ClassVar[int]
    FEATURE_ANGLE_DEG_FIELD_NUMBER: _ClassVar[int]
    FEATURE_EDGES_FIELD_NUMBER: _ClassVar[int]
    GRADATION_FIELD_NUMBER: _ClassVar[int]
    GUARD_INTERSECTIONS_FIELD_NUMBER: _ClassVar[int]
    MAX_EDGE_FIELD_NUMBER: _ClassVar[int]
    MIN_EDGE_FIELD_NUMBER: _ClassVar[int]
    OPTIMIZE_ITERATIONS_FIELD_NUMBER: _ClassVar[int]
    PROJECTION_FIELD_NUMBER: _ClassVar[int]
    REFERENCE_FIELD_NUMBER: _ClassVar[int]
    REFINE_FIELD_NUMBER: _ClassVar[int]
    REPAIR_FIELD_NUMBER: _ClassVar[int]
    SURFACE_FIELD_NUMBER: _ClassVar[int]
    TARGET_EDGE_FIELD_NUMBER: _ClassVar[int]
    TARGET_EDGE_REL_FIELD_NUMBER: _ClassVar[int]
    TIP_DEFECT_DEG_FIELD_NUMBER: _ClassVar[int]
    TOLERANCE_FIELD_NUMBER: _ClassVar[int]
    TOLERANCE_REL_FIELD_NUMBER: _ClassVar[int]
    UNTANGLE_FIELD_NUMBER: _ClassVar[int]
    adapt: bool
    adapt_every: int
    attributes: AttributeMode
    degree: int
    evolve_dt: float
    evolve_time: float
    feature_angle_deg: float
    feature_edges: _containers.RepeatedScalarFieldContainer[int]
    gradation: float
    guard_intersections: bool
    max_edge: float
    min_edge: float
    optimize_iterations: int
    projection: Projection
    reference: str
    refine: RefineOrder
    repair: RepairMode
    surface: ReferenceSurface
    target_edge: float
    target_edge_rel: float
    tip_defect_deg: float
    tolerance: float
    tolerance_rel: float
    untangle: bool
    def __init__(self, optimize_iterations: _Optional[int] = ..., untangle: bool = ..., adapt: bool = ..., target_edge: _Optional[float] = ..., target_edge_rel: _Optional[float] = ..., refine: _Optional[_Union[RefineOrder, str]] = ..., degree: _Optional[int] = ..., projection: _Optional[_Union[Projection, str]] = ..., reference: _Optional[str] = ..., evolve_time: _Optional[float] = ..., evolve_dt: _Optional[float] = ..., adapt_every: _Optional[int] = ..., surface: _Optional[_Union[ReferenceSurface, str]] = ..., repair: _Optional[_Union[RepairMode, str]] = ..., feature_angle_deg: _Optional[float] = ..., feature_edges: _Optional[_Iterable[int]] = ..., tolerance: _Optional[float] = ..., tolerance_rel: _Optional[float] = ..., min_edge: _Optional[float] = ..., max_edge: _Optional[float] = ..., gradation: _Optional[float] = ..., guard_intersections: bool = ..., attributes: _Optional[_Union[AttributeMode, str]] = ..., tip_defect_deg: _Optional[float] = ...) -> None: ...

class JobSpec(_message.Message):
    __slots__ = ["client_tag", "draco_quantization_bits", "glb_uncompressed", "input_format", "options", "output_format", "report", "time_limit_s", "total_bytes"]
    CLIENT_TAG_FIELD_NUMBER: _ClassVar[int]
    DRACO_QUANTIZATION_BITS_FIELD_NUMBER: _ClassVar[int]
    GLB_UNCOMPRESSED_FIELD_NUMBER: _ClassVar[int]
    INPUT_FORMAT_FIELD_NUMBER: _ClassVar[int]
    OPTIONS_FIELD_NUMBER: _ClassVar[int]
    OUTPUT_FORMAT_FIELD_NUMBER: _ClassVar[int]
    REPORT_FIELD_NUMBER: _ClassVar[int]
    TIME_LIMIT_S_FIELD_NUMBER: _ClassVar[int]
    TOTAL_BYTES_FIELD_NUMBER: _ClassVar[int]
    client_tag: str
    draco_quantization_bits: int
    glb_uncompressed: bool
    input_format: MeshFormat
    options: JobOptions
    output_format: MeshFormat
    report: bool
    time_limit_s: float
    total_bytes: int
    def __init__(self, options: _Optional[_Union[JobOptions, _Mapping]] = ..., input_format: _Optional[_Union[MeshFormat, str]] = ..., output_format: _Optional[_Union[MeshFormat, str]] = ..., draco_quantization_bits: _Optional[int] = ..., time_limit_s: _Optional[float] = ..., total_bytes: _Optional[int] = ..., client_tag: _Optional[str] = ..., glb_uncompressed: bool = ..., report: bool = ...) -> None: ...

class JobSummary(_message.Message):
    __slots__ = ["metrics", "queue_seconds", "status", "timings", "total_seconds", "warnings"]
    METRICS_FIELD_NUMBER: _ClassVar[int]
    QUEUE_SECONDS_FIELD_NUMBER: _ClassVar[int]
    STATUS_FIELD_NUMBER: _ClassVar[int]
    TIMINGS_FIELD_NUMBER: _ClassVar[int]
    TOTAL_SECONDS_FIELD_NUMBER: _ClassVar[int]
    WARNINGS_FIELD_NUMBER: _ClassVar[int]
    metrics: IterationMetrics
    queue_seconds: float
    status: str
    timings: _containers.RepeatedCompositeFieldContainer[StageTiming]
    total_seconds: float
    warnings: _containers.RepeatedScalarFieldContainer[str]
    def __init__(self, status: _Optional[str] = ..., metrics: _Optional[_Union[IterationMetrics, _Mapping]] = ..., timings: _Optional[_Iterable[_Union[StageTiming, _Mapping]]] = ..., warnings: _Optional[_Iterable[str]] = ..., total_seconds: _Optional[float] = ..., queue_seconds: _Optional[float] = ...) -> None: ...

class ReferenceMetrics(_message.Message):
    __slots__ = ["ref_dist_max", "ref_dist_rms", "ref_faceted_dist_max", "ref_feature_dist_max", "ref_gauss_curv_err_max", "ref_mean_curv_err_max", "ref_normal_err_max"]
    REF_DIST_MAX_FIELD_NUMBER: _ClassVar[int]
    REF_DIST_RMS_FIELD_NUMBER: _ClassVar[int]
    REF_FACETED_DIST_MAX_FIELD_NUMBER: _ClassVar[int]
    REF_FEATURE_DIST_MAX_FIELD_NUMBER: _ClassVar[int]
    REF_GAUSS_CURV_ERR_MAX_FIELD_NUMBER: _ClassVar[int]
    REF_MEAN_CURV_ERR_MAX_FIELD_NUMBER: _ClassVar[int]
    REF_NORMAL_ERR_MAX_FIELD_NUMBER: _ClassVar[int]
    ref_dist_max: float
    ref_dist_rms: float
    ref_faceted_dist_max: float
    ref_feature_dist_max: float
    ref_gauss_curv_err_max: float
    ref_mean_curv_err_max: float
    ref_normal_err_max: float
    def __init__(self, ref_dist_max: _Optional[float] = ..., ref_dist_rms: _Optional[float] = ..., ref_normal_err_max: _Optional[float] = ..., ref_mean_curv_err_max: _Optional[float] = ..., ref_gauss_curv_err_max: _Optional[float] = ..., ref_feature_dist_max: _Optional[float] = ..., ref_faceted_dist_max: _Optional[float] = ...) -> None: ...

class RemeshEvent(_message.Message):
    __slots__ = ["accepted", "metrics", "report_chunk", "result_chunk", "result_header", "summary"]
    ACCEPTED_FIELD_NUMBER: _ClassVar[int]
    METRICS_FIELD_NUMBER: _ClassVar[int]
    REPORT_CHUNK_FIELD_NUMBER: _ClassVar[int]
    RESULT_CHUNK_FIELD_NUMBER: _ClassVar[int]
    RESULT_HEADER_FIELD_NUMBER: _ClassVar[int]
    SUMMARY_FIELD_NUMBER: _ClassVar[int]
    accepted: Accepted
    metrics: IterationMetrics
    report_chunk: bytes
    result_chunk: bytes
    result_header: ResultHeader
    summary: JobSummary
    def __init__(self, accepted: _Optional[_Union[Accepted, _Mapping]] = ..., metrics: _Optional[_Union[IterationMetrics, _Mapping]] = ..., result_header: _Optional[_Union[ResultHeader, _Mapping]] = ..., result_chunk: _Optional[bytes] = ..., summary: _Optional[_Union[JobSummary, _Mapping]] = ..., report_chunk: _Optional[bytes] = ...) -> None: ...

class RemeshRequest(_message.Message):
    __slots__ = ["mesh_chunk", "spec"]
    MESH_CHUNK_FIELD_NUMBER: _ClassVar[int]
    SPEC_FIELD_NUMBER: _ClassVar[int]
    mesh_chunk: bytes
    spec: JobSpec
    def __init__(self, spec: _Optional[_Union[JobSpec, _Mapping]] = ..., mesh_chunk: _Optional[bytes] = ...) -> None: ...

class ResultHeader(_message.Message):
    __slots__ = ["faces", "format", "total_bytes", "vertices"]
    FACES_FIELD_NUMBER: _ClassVar[int]
    FORMAT_FIELD_NUMBER: _ClassVar[int]
    TOTAL_BYTES_FIELD_NUMBER: _ClassVar[int]
    VERTICES_FIELD_NUMBER: _ClassVar[int]
    faces: int
    format: MeshFormat
    total_bytes: int
    vertices: int
    def __init__(self, format: _Optional[_Union[MeshFormat, str]] = ..., total_bytes: _Optional[int] = ..., vertices: _Optional[int] = ..., faces: _Optional[int] = ...) -> None: ...

class ServerInfo(_message.Message):
    __slots__ = ["auth_required", "input_formats", "limits", "output_formats", "queue_capacity", "queue_depth", "running_jobs", "stages", "tls", "version", "workers"]
    AUTH_REQUIRED_FIELD_NUMBER: _ClassVar[int]
    INPUT_FORMATS_FIELD_NUMBER: _ClassVar[int]
    LIMITS_FIELD_NUMBER: _ClassVar[int]
    OUTPUT_FORMATS_FIELD_NUMBER: _ClassVar[int]
    QUEUE_CAPACITY_FIELD_NUMBER: _ClassVar[int]
    QUEUE_DEPTH_FIELD_NUMBER: _ClassVar[int]
    RUNNING_JOBS_FIELD_NUMBER: _ClassVar[int]
    STAGES_FIELD_NUMBER: _ClassVar[int]
    TLS_FIELD_NUMBER: _ClassVar[int]
    VERSION_FIELD_NUMBER: _ClassVar[int]
    WORKERS_FIELD_NUMBER: _ClassVar[int]
    auth_required: bool
    input_formats: _containers.RepeatedScalarFieldContainer[str]
    limits: ServerLimits
    output_formats: _containers.RepeatedScalarFieldContainer[str]
    queue_capacity: int
    queue_depth: int
    running_jobs: int
    stages: _containers.RepeatedScalarFieldContainer[str]
    tls: bool
    version: str
    workers: int
    def __init__(self, version: _Optional[str] = ..., input_formats: _Optional[_Iterable[str]] = ..., output_formats: _Optional[_Iterable[str]] = ..., limits: _Optional[_Union[ServerLimits, _Mapping]] = ..., workers: _Optional[int] = ..., queue_capacity: _Optional[int] = ..., queue_depth: _Optional[int] = ..., running_jobs: _Optional[int] = ..., stages: _Optional[_Iterable[str]] = ..., auth_required: bool = ..., tls: bool = ...) -> None: ...

class ServerLimits(_message.Message):
    __slots__ = ["job_time_limit_s", "max_iterations", "max_mesh_bytes", "max_message_bytes", "max_streams", "max_vertices"]
    JOB_TIME_LIMIT_S_FIELD_NUMBER: _ClassVar[int]
    MAX_ITERATIONS_FIELD_NUMBER: _ClassVar[int]
    MAX_MESH_BYTES_FIELD_NUMBER: _ClassVar[int]
    MAX_MESSAGE_BYTES_FIELD_NUMBER: _ClassVar[int]
    MAX_STREAMS_FIELD_NUMBER: _ClassVar[int]
    MAX_VERTICES_FIELD_NUMBER: _ClassVar[int]
    job_time_limit_s: float
    max_iterations: int
    max_mesh_bytes: int
    max_message_bytes: int
    max_streams: int
    max_vertices: int
    def __init__(self, max_mesh_bytes: _Optional[int] = ..., max_vertices: _Optional[int] = ..., max_iterations: _Optional[int] = ..., job_time_limit_s: _Optional[float] = ..., max_message_bytes: _Optional[int] = ..., max_streams: _Optional[int] = ...) -> None: ...

class StageTiming(_message.Message):
    __slots__ = ["iterations", "seconds", "stage"]
    ITERATIONS_FIELD_NUMBER: _ClassVar[int]
    SECONDS_FIELD_NUMBER: _ClassVar[int]
    STAGE_FIELD_NUMBER: _ClassVar[int]
    iterations: int
    seconds: float
    stage: str
    def __init__(self, stage: _Optional[str] = ..., seconds: _Optional[float] = ..., iterations: _Optional[int] = ...) -> None: ...

class MeshFormat(int, metaclass=_enum_type_wrapper.EnumTypeWrapper):
    __slots__ = []

class RefineOrder(int, metaclass=_enum_type_wrapper.EnumTypeWrapper):
    __slots__ = []

class Projection(int, metaclass=_enum_type_wrapper.EnumTypeWrapper):
    __slots__ = []

class ReferenceSurface(int, metaclass=_enum_type_wrapper.EnumTypeWrapper):
    __slots__ = []

class RepairMode(int, metaclass=_enum_type_wrapper.EnumTypeWrapper):
    __slots__ = []

class AttributeMode(int, metaclass=_enum_type_wrapper.EnumTypeWrapper):
    __slots__ = []
