# Map predictor for d2 (docs/PREDICTOR.md, docs/RESULTS.md): the same network as predictor_d1 (the paper's
# 11 + 11-layer autoencoder with skips at half its default widths, 224k parameters). The network is
# convolutional and d2 buildings vary in size (sides 20-135 cells on the seed-1 set), so batches are drawn per
# size bucket and padded only to their own maps (learner/predictor_trainer.hpp: size_buckets, orient_batch),
# not to one 160 x 160 canvas.
# Dataset: all 1800 seed-1 maps (the last 180 validate), 12 episodes per map from random starts, 10 snapshots
# each, made once into dataset_cache and read back by later runs and --resume.
# surveyor maps generate --kind d2 --count 1800 --seed 1 --out out/d2_train.mapset
# surveyor train-predictor --maps out/d2_train.mapset --out out/runs_pred/predictor_d2 --config deploy/configs/predictor_d2.yaml
channels: "8,16,16,32,32,32,32,48,48,48,48"
strides: "1,2,1,2,1,2,1,2,1,2,1"
validation_fraction: 0.1
seed: 1
episodes_per_map: 12
snapshots_per_episode: 10
random_walk_fraction: 0.3
nearest_frontier: true
dataset_threads: 2
dataset_cache: out/pred_cache/d2_train_e12s10
threads: 2
batch_size: 16
learning_rate: 0.001
total_steps: 80000
max_minutes: 55
eval_every: 250
validation_samples: 256
tune_maps: 0
checkpoint_seconds: 120
log_seconds: 30
