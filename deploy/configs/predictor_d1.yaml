# Map predictor for d1 (docs/PREDICTOR.md, docs/RESULTS.md): the paper's 11 + 11-layer autoencoder with skips at
# half its default widths (224k parameters, about 4x fewer FLOPs), sized for ~30-45 min on the shared 2-core host.
# surveyor train-predictor --maps out/d1_train1000.mapset --out out/runs_pred/predictor_d1 --config deploy/configs/predictor_d1.yaml
channels: "8,16,16,32,32,32,32,48,48,48,48"
strides: "1,2,1,2,1,2,1,2,1,2,1"
validation_fraction: 0.1
seed: 1
snapshots_per_episode: 8
random_walk_fraction: 0.3
nearest_frontier: true
dataset_threads: 2
threads: 2
batch_size: 16
learning_rate: 0.001
total_steps: 100000
max_minutes: 28
eval_every: 200
validation_samples: 128
tune_maps: 50
checkpoint_seconds: 240
log_seconds: 20
